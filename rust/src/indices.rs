//! Performance indices of Sec. IV-C and IV-D: the local condition index (eqs. 23–25), the
//! general error model (eqs. 26–31), the 2-PPa's error Jacobian (eq. 38) and the local error
//! coefficient, percentage and ratio (eqs. 32–34, with their squares restored: ERRATA 4–5).
//!
//! The per-pose functions are closed forms on fixed-size arrays (no allocation); the general
//! λ×n functions use nalgebra's SVD and serve other mechanisms and the tests.

use crate::design::Design;
use crate::error::{finite, sci, Error, Result, MAX_LENGTH};
use crate::kinematics::Configuration;
use nalgebra::DMatrix;

/// The matrix norm of eqs. 30–31.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Norm {
    /// The spectral (Euclidean) norm, the paper's choice for LECI (ERRATA 6).
    #[default]
    Spectral,
    /// The Frobenius norm, the paper's choice for LCI (eq. 23).
    Frobenius,
}

impl std::str::FromStr for Norm {
    type Err = Error;

    /// `"spectral"` (or `"2"`) or `"frobenius"` (or `"fro"`), as the `norm` argument spells them.
    fn from_str(norm: &str) -> Result<Self> {
        match norm {
            "spectral" | "2" => Ok(Norm::Spectral),
            "frobenius" | "fro" => Ok(Norm::Frobenius),
            _ => Err(Error::invalid("norm", format!("{norm:?}"), "must be \"spectral\" or \"frobenius\"")),
        }
    }
}

/// LCI = ‖J‖_F ‖J⁻¹‖_F (eq. 23). For a 2×2 matrix ‖J⁻¹‖_F = ‖J‖_F / |det J|, so
/// LCI = ‖J‖_F² / |det J|; infinite at a singularity. With J = [[1, y/η₁], [1, y/η₂]] that is
/// (2η₁²η₂² + y²(η₁² + η₂²)) / (|η₁η₂| |y| |η₁ − η₂|), one division (the vector loops pay most
/// for divisions); [`lci_eq24`] is its independent oracle.
#[inline(always)]
pub fn lci(d: &Design, q: &Configuration) -> f64 {
    let (e1, e2, y) = (q.eta1(d), q.eta2(d), q.y_p);
    let (a, b) = (e1 * e1, e2 * e2);
    (2.0 * a * b + y * y * (a + b)) / ((e1 * e2).abs() * y.abs() * (e1 - e2).abs())
}

/// [`lci_eq24`] with its arguments checked, as the Python API takes them: L2, L4 in
/// (0, [`MAX_LENGTH`]] mm and 0 < |y_P| < min(L2, L4); refused too where y_P is so close to the
/// singularity at 0 that LCI ~ 1/|y_P| overflows.
pub fn lci_closed_form(l2: f64, l4: f64, y: f64) -> Result<f64> {
    for (n, v) in [("L2", l2), ("L4", l4)] {
        if !(finite(n, v)? > 0.0 && v <= MAX_LENGTH) {
            return Err(Error::invalid(n, v, format!("must be > 0 and at most {} mm", sci(MAX_LENGTH))));
        }
    }
    let y = finite("y_P", y)?;
    if !(y != 0.0 && y.abs() < l2.min(l4)) {
        return Err(Error::invalid("y_P", y, "must satisfy 0 < |y_P| < min(L2, L4)"));
    }
    let v = lci_eq24(l2, l4, y);
    if !v.is_finite() {
        return Err(Error::invalid("y_P", y, "is too close to the singularity at y_P = 0: LCI overflows"));
    }
    Ok(v)
}

/// Eq. 24: LCI from y_P, L2 and L4 alone (δ₂ = L4² − y², δ₃ = L2² − y²). An independent oracle
/// for [`lci`]; for L2 = L4 it reduces to eq. 25, L2² / (|y| √(L2² − y²)).
pub fn lci_eq24(l2: f64, l4: f64, y: f64) -> f64 {
    let d2 = l4 * l4 - y * y;
    let d3 = l2 * l2 - y * y;
    ((d2 + d3) * y * y + 2.0 * d2 * d3) / (y.abs() * ((d2.sqrt() + d3.sqrt()).powi(2) * d2 * d3).sqrt())
}

/// The error sources of eq. 39, in the columns' order.
pub const ERROR_SOURCES: [&str; 7] = ["x_A5", "x_B5", "L2", "L3", "L4", "L5", "L6"];

/// J_E = J_XE⁻¹ J_LES of eq. 38 (2×7): how each error source moves the platform point.
///
/// J_XE = [[η₁, y], [η₂, y]] is J_X; its inverse is written out (det = y(η₁ − η₂)).
#[inline]
pub fn error_jacobian(d: &Design, q: &Configuration) -> [[f64; 7]; 2] {
    let (e1, e2, y) = (q.eta1(d), q.eta2(d), q.y_p);
    let les = [[e1, 0.0, d.l2, e1, 0.0, 0.0, e1], [0.0, e2, 0.0, 0.0, d.l4, -e2, -e2]];
    // One division for the four entries: divisions are what the vector loops pay for most.
    let r = 1.0 / (y * (e1 - e2));
    let inv = [[y * r, -y * r], [-e2 * r, e1 * r]];
    let mut out = [[0.0; 7]; 2];
    for (row, inv_row) in out.iter_mut().zip(inv.iter()) {
        for (k, v) in row.iter_mut().enumerate() {
            *v = inv_row[0] * les[0][k] + inv_row[1] * les[1][k];
        }
    }
    out
}

/// The local error indices of a 2×n error Jacobian, whose rows are the DOFs Tx, Ty (ERRATA 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorIndices {
    /// ‖EJ‖ ‖EJ⁺‖ (eq. 31).
    pub leci: f64,
    /// LEC(Tx), LEC(Ty): the rows' Euclidean norms (eq. 32).
    pub lec: [f64; 2],
    /// LEP(Tx), LEP(Ty): LEC over ‖EJ‖_F (eq. 33).
    pub lep: [f64; 2],
    /// LER(Tx/Ty), LER(Ty/Tx) (eq. 34).
    pub ler: [f64; 2],
}

impl ErrorIndices {
    /// From the rows of a 2×n matrix through its 2×2 Gram matrix G = EJ EJᵀ, whose eigenvalues
    /// are the squared singular values: closed forms, no SVD.
    #[inline]
    pub fn from_rows<const N: usize>(m: &[[f64; N]; 2], norm: Norm) -> ErrorIndices {
        let (mut g11, mut g12, mut g22) = (0.0, 0.0, 0.0);
        for (a, b) in m[0].iter().zip(m[1].iter()) {
            g11 += a * a;
            g12 += a * b;
            g22 += b * b;
        }
        let tr = g11 + g22;
        let det = g11 * g22 - g12 * g12;
        let leci = match norm {
            Norm::Spectral => {
                let half = 0.5 * (g11 - g22);
                let big = 0.5 * tr + (half * half + g12 * g12).sqrt();
                (big * big / det).sqrt()
            }
            Norm::Frobenius => tr / det.sqrt(),
        };
        let (lx, ly) = (g11.sqrt(), g22.sqrt());
        let rf = 1.0 / tr.sqrt();
        ErrorIndices {
            leci: if det > 0.0 { leci } else { f64::INFINITY },
            lec: [lx, ly],
            lep: [lx * rf, ly * rf],
            ler: {
                let r = 1.0 / (lx * ly);
                [g11 * r, g22 * r]
            },
        }
    }

    /// The indices of the 2-PPa at a configuration (eq. 38 then eqs. 31–34).
    #[inline]
    pub fn at(d: &Design, q: &Configuration, norm: Norm) -> ErrorIndices {
        ErrorIndices::from_rows(&error_jacobian(d, q), norm)
    }
}

/// ‖M‖ ‖M⁺‖ for any λ×n matrix (eq. 31), by SVD. Infinite when M is numerically rank
/// deficient: its smallest singular value at most `max(λ, n) ε σ_max` (NumPy's `matrix_rank`
/// tolerance), where the condition index diverges; also for a non-finite M.
///
/// M is scaled by its largest entry first (the index is scale-free), so that entries near the
/// overflow threshold neither overflow the SVD nor the sums of squares.
pub fn condition_index(m: &DMatrix<f64>, norm: Norm) -> f64 {
    let scale = m.amax();
    if !(scale > 0.0 && scale.is_finite()) {
        return f64::INFINITY;
    }
    let sv = (m / scale).singular_values();
    let (smax, smin) = (sv.max(), sv.min());
    if !(smin > m.nrows().max(m.ncols()) as f64 * f64::EPSILON * smax) {
        return f64::INFINITY;
    }
    match norm {
        Norm::Spectral => smax / smin,
        Norm::Frobenius => {
            // √(Σσ²) √(Σσ⁻²), each sum scaled by its largest term.
            let a: f64 = sv.iter().map(|s| (s / smax).powi(2)).sum();
            let b: f64 = sv.iter().map(|s| (smin / s).powi(2)).sum();
            (a * b).sqrt() * (smax / smin)
        }
    }
}

/// The error Jacobians of eq. 29 from those of eq. 28.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorModel {
    /// J_E = J_XE⁻¹ [J_LES J_AES]: all error sources.
    pub j_e: DMatrix<f64>,
    /// J_LE = J_XE⁻¹ J_LES: linear sources (lengths and linear joints).
    pub j_le: DMatrix<f64>,
    /// J_AE = J_XE⁻¹ J_AES: angular sources; absent when the mechanism has none.
    pub j_ae: Option<DMatrix<f64>>,
}

impl ErrorModel {
    /// Solves eq. 28 for eq. 29. J_XE must be square and invertible; J_LES and J_AES must have
    /// as many rows as J_XE.
    pub fn new(j_xe: &DMatrix<f64>, j_les: &DMatrix<f64>, j_aes: Option<&DMatrix<f64>>) -> Result<ErrorModel> {
        let lam = j_xe.nrows();
        if j_xe.ncols() != lam || lam == 0 {
            return Err(Error::invalid("J_XE", format!("{}x{}", lam, j_xe.ncols()), "must be square and non-empty"));
        }
        for (name, m) in [("J_XE", Some(j_xe)), ("J_LES", Some(j_les)), ("J_AES", j_aes)] {
            if let Some(m) = m {
                if m.iter().any(|v| !v.is_finite()) {
                    return Err(Error::invalid(name, "a non-finite entry", "entries must be finite"));
                }
            }
        }
        if j_les.nrows() != lam || j_les.ncols() == 0 {
            return Err(Error::invalid(
                "J_LES",
                format!("{}x{}", j_les.nrows(), j_les.ncols()),
                format!("must have {lam} rows and at least 1 column"),
            ));
        }
        if let Some(a) = j_aes {
            if a.nrows() != lam || a.ncols() == 0 {
                return Err(Error::invalid(
                    "J_AES",
                    format!("{}x{}", a.nrows(), a.ncols()),
                    format!("must have {lam} rows and at least 1 column"),
                ));
            }
        }
        let inv =
            j_xe.clone().try_inverse().filter(|m| m.iter().all(|v| v.is_finite())).ok_or_else(|| {
                Error::invalid("J_XE", "a singular matrix", "must be invertible (the pose is singular)")
            })?;
        let j_le = &inv * j_les;
        let j_ae = j_aes.map(|a| &inv * a);
        let overflows = |m: &DMatrix<f64>| m.iter().any(|v| !v.is_finite());
        if overflows(&j_le) || j_ae.as_ref().is_some_and(overflows) {
            return Err(Error::invalid(
                "J_XE",
                "a nearly singular matrix",
                "J_XE⁻¹ J_LES (or J_AES) overflows: the pose is (nearly) singular",
            ));
        }
        let j_e = match &j_ae {
            Some(a) => {
                let mut e = DMatrix::zeros(lam, j_le.ncols() + a.ncols());
                e.columns_mut(0, j_le.ncols()).copy_from(&j_le);
                e.columns_mut(j_le.ncols(), a.ncols()).copy_from(a);
                e
            }
            None => j_le.clone(),
        };
        Ok(ErrorModel { j_e, j_le, j_ae })
    }
}

/// LEC of every DOF (row) of an error Jacobian (eq. 32 with the square restored).
pub fn lec(m: &DMatrix<f64>) -> Vec<f64> {
    m.row_iter().map(|r| r.norm()).collect()
}

/// LEP of every DOF (eq. 33): LEC(i) / ‖EJ‖_F.
pub fn lep(m: &DMatrix<f64>) -> Vec<f64> {
    let f = m.norm();
    lec(m).into_iter().map(|v| v / f).collect()
}

/// LER(i/k) for every ordered pair i ≠ k (eq. 34), as (i, k, value).
pub fn ler(m: &DMatrix<f64>) -> Vec<(usize, usize, f64)> {
    let l = lec(m);
    let mut out = Vec::new();
    for i in 0..l.len() {
        for k in 0..l.len() {
            if i != k {
                out.push((i, k, l[i] / l[k]));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{solve_fk, solve_ik, AssemblyMode};

    #[test]
    fn norm_parses_its_names_and_aliases() {
        assert_eq!("spectral".parse::<Norm>(), Ok(Norm::Spectral));
        assert_eq!("2".parse::<Norm>(), Ok(Norm::Spectral));
        assert_eq!("frobenius".parse::<Norm>(), Ok(Norm::Frobenius));
        assert_eq!("fro".parse::<Norm>(), Ok(Norm::Frobenius));
        let e = "l2".parse::<Norm>().unwrap_err().to_string();
        assert_eq!(e, r#"norm = "l2": must be "spectral" or "frobenius""#);
    }

    #[test]
    fn lci_closed_form_checks_its_arguments() {
        assert_eq!(lci_closed_form(100.0, 100.0, 50.0), Ok(lci_eq24(100.0, 100.0, 50.0)));
        let msg = |r: Result<f64>| r.unwrap_err().to_string();
        assert_eq!(msg(lci_closed_form(0.0, 100.0, 50.0)), "L2 = 0: must be > 0 and at most 1e9 mm");
        assert_eq!(msg(lci_closed_form(100.0, f64::INFINITY, 50.0)), "L4 = inf: must be a finite number");
        assert_eq!(msg(lci_closed_form(100.0, 80.0, 80.0)), "y_P = 80: must satisfy 0 < |y_P| < min(L2, L4)");
        assert_eq!(msg(lci_closed_form(100.0, 80.0, 0.0)), "y_P = 0: must satisfy 0 < |y_P| < min(L2, L4)");
        assert!(msg(lci_closed_form(100.0, 80.0, 1e-320)).contains("LCI overflows"));
    }

    #[test]
    fn lci_closed_forms_agree() {
        let d = Design::with_lengths(260.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 0]).unwrap();
        for y in [10.0, 45.0, 80.0, 89.0] {
            let (q, _) = solve_ik(&d, 120.0, y);
            assert!((lci(&d, &q) - lci_eq24(d.l2, d.l4, y)).abs() < 1e-9 * lci(&d, &q));
        }
        let p = Design::paper();
        let (q, _) = solve_ik(&p, 90.0, 71.0);
        let eq25 = 100.0f64.powi(2) / (71.0 * (100.0f64.powi(2) - 71.0 * 71.0).sqrt());
        assert!((lci(&p, &q) - eq25).abs() < 1e-12);
        assert!((lci(&p, &q) - 2.000067).abs() < 5e-7);
    }

    #[test]
    fn error_jacobian_is_the_fk_derivative() {
        // Perturb each of the seven error sources and differentiate the exact FK.
        let d = Design::with_lengths(260.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 0]).unwrap();
        let (q, _) = solve_ik(&d, 120.0, 62.0);
        let je = error_jacobian(&d, &q);
        let h = 1e-6;
        #[allow(clippy::needless_range_loop)]
        for k in 0..7 {
            let fk = |s: f64| {
                let mut dd = d;
                let (mut xa, mut xb) = (q.x_a5, q.x_b5);
                match k {
                    0 => xa += s,
                    1 => xb += s,
                    2 => dd.l2 += s,
                    3 => dd.l3 += s,
                    4 => dd.l4 += s,
                    5 => dd.l5 += s,
                    _ => dd.l6 += s,
                }
                solve_fk(&dd, xa, xb, AssemblyMode::Up).0
            };
            let (p, m) = (fk(h), fk(-h));
            let fd = [(p.x_p - m.x_p) / (2.0 * h), (p.y_p - m.y_p) / (2.0 * h)];
            assert!(
                (fd[0] - je[0][k]).abs() < 1e-6 && (fd[1] - je[1][k]).abs() < 1e-6,
                "source {k}: {fd:?} vs {} {}",
                je[0][k],
                je[1][k]
            );
        }
    }

    #[test]
    fn closed_form_indices_match_the_general_svd_path() {
        let d = Design::with_lengths(260.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 0]).unwrap();
        let (q, _) = solve_ik(&d, 120.0, 62.0);
        let je = error_jacobian(&d, &q);
        let m = DMatrix::from_fn(2, 7, |i, j| je[i][j]);
        for norm in [Norm::Spectral, Norm::Frobenius] {
            let fast = ErrorIndices::from_rows(&je, norm);
            assert!((fast.leci - condition_index(&m, norm)).abs() < 1e-10 * fast.leci);
        }
        let fast = ErrorIndices::from_rows(&je, Norm::Spectral);
        assert!((fast.lec[0] - lec(&m)[0]).abs() < 1e-12 && (fast.lep[1] - lep(&m)[1]).abs() < 1e-12);
        assert!((fast.ler[0] - ler(&m)[0].2).abs() < 1e-12);
        // The general model rebuilt from J_XE and J_LES gives the same J_E.
        let (e1, e2, y) = (q.eta1(&d), q.eta2(&d), q.y_p);
        let jxe = DMatrix::from_row_slice(2, 2, &[e1, y, e2, y]);
        let jles = DMatrix::from_row_slice(2, 7, &[e1, 0., d.l2, e1, 0., 0., e1, 0., e2, 0., 0., d.l4, -e2, -e2]);
        let model = ErrorModel::new(&jxe, &jles, None).unwrap();
        assert!((model.j_e - m).abs().max() < 1e-12);
        assert!(model.j_ae.is_none());
    }

    #[test]
    fn symmetric_design_rows_are_orthogonal() {
        // ERRATA: for L2 = L4, L3 = L5 the rows of J_E are orthogonal, so LECI = max(LER, 1/LER).
        let d = Design::paper();
        let (q, _) = solve_ik(&d, 97.5, 77.0);
        let e = ErrorIndices::at(&d, &q, Norm::Spectral);
        assert!((e.leci - e.ler[0].max(e.ler[1])).abs() < 1e-12);
        assert!((e.leci - 1.00262).abs() < 5e-6, "{}", e.leci);
    }

    #[test]
    fn the_condition_index_is_scale_free_and_never_nan() {
        let m = DMatrix::from_row_slice(2, 2, &[3.0, 1.0, 1.0, 2.0]);
        for norm in [Norm::Spectral, Norm::Frobenius] {
            let k = condition_index(&m, norm);
            for s in [1e-300, 1e-150, 1e150, 1e300] {
                let ks = condition_index(&(&m * s), norm);
                assert!((ks - k).abs() <= 1e-12 * k, "{norm:?} at scale {s}: {ks} vs {k}");
            }
            // diag(1e200, 1) is numerically rank deficient: unbounded, not NaN, not an overflow.
            assert_eq!(condition_index(&DMatrix::from_diagonal(&nalgebra::dvector![1e200, 1.0]), norm), f64::INFINITY);
            assert_eq!(condition_index(&DMatrix::zeros(2, 3), norm), f64::INFINITY);
        }
    }
}
