//! A small dense QP `min 1/2 z^T P z + q^T z  s.t.  A z <= b`, solved with
//! clarabel. Only finite rows are ever added: clarabel misbehaves with
//! infinite bounds (its issues 216-218), so inactive constraints are left out.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};
use nalgebra::{DMatrix, DVector};

use super::Constraint;

/// Solver outcome, as clarabel reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum QpStatus {
    Solved,
    AlmostSolved,
    Infeasible,
    MaxIterations,
    NumericalError,
    Other,
    SetupFailed,
}

impl QpStatus {
    /// Solved and AlmostSolved are accepted; everything else gets a safe command.
    pub fn accepted(&self) -> bool {
        matches!(self, QpStatus::Solved | QpStatus::AlmostSolved)
    }

    fn from_clarabel(s: SolverStatus) -> Self {
        match s {
            SolverStatus::Solved => QpStatus::Solved,
            SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible
            | SolverStatus::DualInfeasible
            | SolverStatus::AlmostPrimalInfeasible
            | SolverStatus::AlmostDualInfeasible => QpStatus::Infeasible,
            SolverStatus::MaxIterations | SolverStatus::MaxTime => QpStatus::MaxIterations,
            SolverStatus::NumericalError | SolverStatus::InsufficientProgress => QpStatus::NumericalError,
            _ => QpStatus::Other,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Qp {
    pub p: DMatrix<f64>,
    pub q: DVector<f64>,
    pub a: Vec<Vec<f64>>,
    pub b: Vec<f64>,
    /// Constraint group of each row (for checks and logs).
    pub groups: Vec<Constraint>,
}

impl Qp {
    pub fn new(n: usize) -> Self {
        Self { p: DMatrix::zeros(n, n), q: DVector::zeros(n), a: vec![], b: vec![], groups: vec![] }
    }

    pub fn n(&self) -> usize {
        self.q.len()
    }

    /// Adds `row . z <= bound`; a row with a non-finite entry is left out.
    pub fn push(&mut self, row: Vec<f64>, bound: f64, group: Constraint) {
        debug_assert_eq!(row.len(), self.n());
        if bound.is_finite() && row.iter().all(|v| v.is_finite()) {
            self.a.push(row);
            self.b.push(bound);
            self.groups.push(group);
        }
    }

    /// Largest violation `row . z - bound` over the rows (<= 0 when all hold).
    pub fn max_violation(&self, z: &[f64]) -> f64 {
        self.a
            .iter()
            .zip(&self.b)
            .map(|(r, b)| r.iter().zip(z).map(|(a, x)| a * x).sum::<f64>() - b)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    pub fn solve(&self) -> Result<(Vec<f64>, QpStatus), String> {
        let n = self.n();
        // clarabel takes the upper triangle of P
        let sym: Vec<Vec<f64>> =
            (0..n).map(|i| (0..n).map(|j| 0.5 * (self.p[(i, j)] + self.p[(j, i)])).collect()).collect();
        let p = CscMatrix::from(&sym).to_triu();
        let m = self.a.len();
        // (from rows, an empty A would lose its column count)
        let a = if m > 0 { CscMatrix::from(&self.a) } else { CscMatrix::zeros((0, n)) };
        let settings =
            DefaultSettingsBuilder::default().verbose(false).max_iter(100).build().map_err(|e| format!("{e:?}"))?;
        let cones = if m > 0 { vec![NonnegativeConeT(m)] } else { vec![] };
        let q: Vec<f64> = self.q.iter().cloned().collect();
        let mut solver = DefaultSolver::new(&p, &q, &a, &self.b, &cones, settings).map_err(|e| format!("{e:?}"))?;
        solver.solve();
        Ok((solver.solution.x.clone(), QpStatus::from_clarabel(solver.solution.status)))
    }
}
