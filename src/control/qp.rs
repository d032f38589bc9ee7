//! A small dense QP `min 1/2 z^T P z + q^T z  s.t.  E z = 0, A z <= b`, solved with
//! clarabel. Only finite rows are ever added: clarabel misbehaves with
//! infinite bounds (its issues 216-218), so inactive constraints are left out.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT};
use nalgebra::{DMatrix, DVector};

use super::Constraint;

/// Solver outcome, as clarabel reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum QpStatus {
    /// Solved to clarabel's full accuracy.
    Solved,
    /// Solved to clarabel's reduced accuracy (accepted).
    AlmostSolved,
    /// Primal or dual infeasible, or almost.
    Infeasible,
    /// Out of iterations (100) or time.
    MaxIterations,
    /// A numerical error or insufficient progress.
    NumericalError,
    /// Any other status clarabel reports.
    Other,
    /// The solver could not be set up: nothing was solved.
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

/// A dense QP over `n` variables, `min 1/2 z^T P z + q^T z  s.t.  A z <= b`,
/// built row by row and solved with clarabel.
///
/// The controller's variables are the joint velocities, then one slack per FoV
/// plane when the visibility constraint is in. Every row belongs to a
/// [`Constraint`] group (kept in `groups`, for checks and logs). [`Qp::push`]
/// drops rows with a non-finite entry or bound, so that they never reach
/// clarabel as infinite bounds, and counts them (`dropped`).
#[derive(Debug, Clone, PartialEq)]
pub struct Qp {
    /// The quadratic term P (n x n; only its symmetric part counts).
    pub p: DMatrix<f64>,
    /// The linear term q (n).
    pub q: DVector<f64>,
    /// Inequality rows of A (each of length n).
    pub a: Vec<Vec<f64>>,
    /// Bounds b, one per row of A.
    pub b: Vec<f64>,
    /// Constraint group of each row (for checks and logs).
    pub groups: Vec<Constraint>,
    /// Rows left out by [`Qp::push`] for a non-finite entry or bound.
    pub dropped: usize,
    /// Equality rows `row . z = 0` (a differential base's no-sideways
    /// velocity); never relaxed or left out.
    pub eq: Vec<Vec<f64>>,
}

impl Qp {
    /// An empty QP over `n` variables: P = 0, q = 0, no rows.
    pub fn new(n: usize) -> Self {
        Self {
            p: DMatrix::zeros(n, n),
            q: DVector::zeros(n),
            a: vec![],
            b: vec![],
            groups: vec![],
            dropped: 0,
            eq: vec![],
        }
    }

    /// Number of variables.
    pub fn n(&self) -> usize {
        self.q.len()
    }

    /// Adds `row . z <= bound`; a row with a non-finite entry is left out
    /// and counted in `dropped`.
    pub fn push(&mut self, row: Vec<f64>, bound: f64, group: Constraint) {
        debug_assert_eq!(row.len(), self.n());
        if bound.is_finite() && row.iter().all(|v| v.is_finite()) {
            self.a.push(row);
            self.b.push(bound);
            self.groups.push(group);
        } else {
            self.dropped += 1;
        }
    }

    /// Adds `row . z = 0` (a row with a non-finite entry is left out and
    /// counted in `dropped`).
    pub fn push_eq(&mut self, row: Vec<f64>) {
        debug_assert_eq!(row.len(), self.n());
        if row.iter().all(|v| v.is_finite()) {
            self.eq.push(row);
        } else {
            self.dropped += 1;
        }
    }

    /// The last resort for an infeasible QP: each row of `groups` that the
    /// current state violates (bound < 0: the row asks the robot to move out
    /// of a margin or back inside a limit, maybe faster than the velocity
    /// limits allow) gets a slack `s >= 0` in `row . z <= bound + s`, bounded
    /// by `s <= -bound` and weighted `weight (s + s^2)`. At worst the row then
    /// reads `row . z <= 0`: the robot never moves further into the margin or
    /// past the limit, and z = 0 is always feasible when the other rows hold
    /// at 0. Rows that hold now stay hard. Returns the QP over `n + k`
    /// variables (the slacks last) and `k`, the rows given a slack.
    pub fn relaxed(&self, groups: &[Constraint], weight: f64) -> (Qp, usize) {
        let soft: Vec<usize> =
            (0..self.a.len()).filter(|&i| groups.contains(&self.groups[i]) && self.b[i] < 0.0).collect();
        let (n, k) = (self.n(), soft.len());
        let mut r = Qp::new(n + k);
        r.p.view_mut((0, 0), (n, n)).copy_from(&self.p);
        r.q.rows_mut(0, n).copy_from(&self.q);
        r.dropped = self.dropped;
        r.eq = self.eq.iter().map(|e| [e.as_slice(), &vec![0.0; k]].concat()).collect();
        for (i, (row, &b)) in self.a.iter().zip(&self.b).enumerate() {
            let mut long = row.clone();
            long.resize(n + k, 0.0);
            if let Some(j) = soft.iter().position(|&s| s == i) {
                long[n + j] = -1.0;
            }
            r.push(long, b, self.groups[i]);
        }
        for (j, &i) in soft.iter().enumerate() {
            r.p[(n + j, n + j)] = 2.0 * weight;
            r.q[n + j] = weight;
            let mut lo = vec![0.0; n + k];
            lo[n + j] = -1.0;
            r.push(lo.clone(), 0.0, self.groups[i]);
            lo[n + j] = 1.0;
            r.push(lo, -self.b[i], self.groups[i]);
        }
        (r, k)
    }

    /// The same QP with the rows of `group` left out.
    pub fn without(&self, group: Constraint) -> Qp {
        let keep: Vec<usize> = (0..self.a.len()).filter(|&i| self.groups[i] != group).collect();
        Qp {
            p: self.p.clone(),
            q: self.q.clone(),
            a: keep.iter().map(|&i| self.a[i].clone()).collect(),
            b: keep.iter().map(|&i| self.b[i]).collect(),
            groups: keep.iter().map(|&i| self.groups[i]).collect(),
            dropped: self.dropped,
            eq: self.eq.clone(),
        }
    }

    /// Largest violation `row . z - bound` over the rows, and `|row . z|`
    /// over the equality rows (<= 0 when all hold).
    pub fn max_violation(&self, z: &[f64]) -> f64 {
        let dot = |r: &[f64]| r.iter().zip(z).map(|(a, x)| a * x).sum::<f64>();
        let ineq = self.a.iter().zip(&self.b).map(|(r, b)| dot(r) - b);
        let eq = self.eq.iter().map(|r| dot(r).abs());
        ineq.chain(eq).fold(f64::NEG_INFINITY, f64::max)
    }

    /// Solves with clarabel (at most 100 iterations): the solution `z` and the status,
    /// or a message when the solver cannot be set up.
    pub fn solve(&self) -> Result<(Vec<f64>, QpStatus), String> {
        let n = self.n();
        // clarabel takes the upper triangle of P
        let sym: Vec<Vec<f64>> =
            (0..n).map(|i| (0..n).map(|j| 0.5 * (self.p[(i, j)] + self.p[(j, i)])).collect()).collect();
        let p = CscMatrix::from(&sym).to_triu();
        let (me, m) = (self.eq.len(), self.a.len());
        // the equality rows first (clarabel's zero cone), then the inequalities
        let stacked: Vec<Vec<f64>>;
        let (rows, b) = if me == 0 {
            (&self.a, std::borrow::Cow::Borrowed(&self.b))
        } else {
            stacked = self.eq.iter().chain(&self.a).cloned().collect();
            (&stacked, std::borrow::Cow::Owned(std::iter::repeat_n(0.0, me).chain(self.b.iter().cloned()).collect()))
        };
        // (from rows, an empty A would lose its column count)
        let a = if me + m > 0 { CscMatrix::from(rows) } else { CscMatrix::zeros((0, n)) };
        let settings =
            DefaultSettingsBuilder::default().verbose(false).max_iter(100).build().map_err(|e| format!("{e:?}"))?;
        let mut cones = vec![];
        if me > 0 {
            cones.push(ZeroConeT(me));
        }
        if m > 0 {
            cones.push(NonnegativeConeT(m));
        }
        let q: Vec<f64> = self.q.iter().cloned().collect();
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|e| format!("{e:?}"))?;
        solver.solve();
        Ok((solver.solution.x.clone(), QpStatus::from_clarabel(solver.solution.status)))
    }
}
