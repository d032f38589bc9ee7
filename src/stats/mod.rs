//! Statistics for reports: the paper's Bayesian difference of means
//! (Kruschke's BEST, [`best`]) on a slice sampler with R-hat and ESS ([`mcmc`]).

pub mod best;
pub mod mcmc;

/// Mean and sample standard deviation (NaN sd for fewer than two values).
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    if v.len() < 2 {
        return (m, f64::NAN);
    }
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64;
    (m, var.sqrt())
}
