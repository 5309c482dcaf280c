//! The general engine against its oracle, the 2-PPa's closed forms, and against identities
//! (FK∘IK, finite differences) on mechanisms that have no closed form here.

// Index loops read as the matrices they compare.
#![allow(clippy::needless_range_loop)]

use super::analysis::{
    check, error_indices, error_jacobian, jacobians, perturbed, set_error_sources, sources, MAX_SOURCES,
};
use super::model::{Joint, JointKind, Limb, Mechanism};
use super::solve::{fk_all, fk_newton, ik, State};
use super::workspace::{global_indices, search};
use crate::cancel::NEVER;
use crate::constraints;
use crate::design::Design;
use crate::grid::Grid;
use crate::indices::{self, ErrorIndices, Norm};
use crate::kinematics::{jacobian, jq_jx, solve_fk, solve_ik, AssemblyMode};
use crate::reason::Reason;
use crate::workspace::{self, Path};
use std::f64::consts::PI;

fn designs() -> Vec<Design> {
    vec![
        Design::paper(),
        Design::with_lengths(220.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 0]).unwrap(),
        Design::with_lengths(300.0, 140.0, 30.0, 110.0, 20.0, -40.0, 6.0, [0, 1]).unwrap(),
    ]
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn ik_fk_and_jacobians_equal_the_closed_forms() {
    for d in designs() {
        let m = Mechanism::from_design(&d);
        for i in 0..25 {
            for j in 1..20 {
                let (x, y) = (30.0 + 6.0 * i as f64, d.l2.min(d.l4) * j as f64 / 20.5);
                let (q, r) = solve_ik(&d, x, y);
                assert!(r.is_ok());
                let s = ik(&m, [x, y], None).expect("reachable");
                assert!(close(s.q[0][0], q.x_a5, 1e-9) && close(s.q[1][0], q.x_b5, 1e-9), "{x} {y}");
                assert!(close(s.q[0][1], q.theta1, 1e-9) && close(s.q[1][1], q.theta2, 1e-9));
                assert_eq!(check(&m, &s), constraints::check(&d, &q), "{d:?} at ({x}, {y})");
                let jac = jacobians(&m, &s);
                let (jq, jx) = jq_jx(&d, &q);
                let jj = jacobian(&d, &q);
                for r in 0..2 {
                    assert!(close(jac.j_q[r], jq[r][r], 1e-9));
                    for c in 0..2 {
                        assert!(close(jac.j_x[r][c], jx[r][c], 1e-9) && close(jac.j[r][c], jj[r][c], 1e-9));
                    }
                }
                assert!(close(jac.lci(), indices::lci(&d, &q), 1e-9));
                let roots = fk_all(&m, [q.x_a5, q.x_b5]);
                let (up, _) = solve_fk(&d, q.x_a5, q.x_b5, AssemblyMode::Up);
                let (down, _) = solve_fk(&d, q.x_a5, q.x_b5, AssemblyMode::Down);
                assert_eq!(roots.len(), 2, "two assembly modes at ({x}, {y})");
                let (hi, lo) = (roots[0], roots[1]);
                assert!(close(hi.x[0], up.x_p, 1e-9) && close(hi.x[1], up.y_p, 1e-9));
                assert!(close(hi.q[0][1], up.theta1, 1e-9) && close(hi.q[1][1], up.theta2, 1e-9));
                assert!(close(lo.x[0], down.x_p, 1e-9) && close(lo.x[1], down.y_p, 1e-9));
            }
        }
    }
}

#[test]
fn error_model_equals_eq_38_with_the_papers_sources() {
    for d in designs() {
        let m = Mechanism::from_design(&d);
        for (x, y) in [(90.0, 60.0), (110.0, 85.0), (130.0, 30.0)] {
            let (q, _) = solve_ik(&d, x, y);
            let s = ik(&m, [x, y], None).unwrap();
            let mut je = [[0.0; MAX_SOURCES]; 2];
            assert_eq!(error_jacobian(&m, &s, &mut je), Some(7));
            let oracle = indices::error_jacobian(&d, &q);
            for r in 0..2 {
                for c in 0..7 {
                    assert!(close(je[r][c], oracle[r][c], 1e-9), "{r} {c}: {} vs {}", je[r][c], oracle[r][c]);
                }
            }
            for norm in [Norm::Spectral, Norm::Frobenius] {
                let (a, b) = (error_indices(&m, &s, norm).unwrap(), ErrorIndices::at(&d, &q, norm));
                assert!(
                    close(a.leci, b.leci, 1e-9) && close(a.lec[0], b.lec[0], 1e-9) && close(a.ler[1], b.ler[1], 1e-9)
                );
            }
        }
    }
}

/// True when some joint value of the closed form lies within `tol` of a limit it is checked
/// against: only there may rounding tell the two engines apart.
fn near_a_limit(d: &Design, x: f64, y: f64, tol: f64) -> bool {
    // On |y| = L2 or L4 the limb sits on its type-I boundary (a double root), where Newton
    // converges only linearly and x_A5 = x_P up to rounding (the order constraint).
    if (y.abs() - d.l2).abs() < tol || (y.abs() - d.l4).abs() < tol {
        return true;
    }
    let (q, r) = solve_ik(d, x, y);
    if !r.is_ok() {
        return false;
    }
    let near = |v: f64, r: [f64; 2]| (v - r[0]).abs() < tol || (v - r[1]).abs() < tol;
    near(q.x_a5, d.x_a5_range)
        || near(q.x_b5, d.x_b5_range)
        || near(q.theta1, d.theta1_range)
        || near(q.theta2, d.theta2_range)
        || ((q.x_b5 - q.x_a5).abs() - d.l3 - d.l5).abs() < tol
}

#[test]
fn workspace_reasons_and_global_indices_equal_the_closed_forms() {
    for d in designs() {
        let m = Mechanism::from_design(&d);
        let g = Grid::new([0.0, d.l1], [0.0, d.l2.min(d.l4)], 2.0, [0.5, 0.0]).unwrap();
        let oracle = workspace::search(&d, &g, &[], Norm::Spectral, Path::Nodes, &NEVER).unwrap();
        for path in [Path::Nodes, Path::Rows] {
            let map = search(&m, &g, Norm::Spectral, path, &NEVER).unwrap();
            for (k, (a, b)) in map.reason.iter().zip(oracle.reason.iter()).enumerate() {
                let (x, y) = (g.x(k % g.nx), g.y(k / g.nx));
                assert!(a == b || near_a_limit(&d, x, y, 1e-9), "{path:?} ({x}, {y}): {a} vs {b}");
            }
        }
    }
    // The paper's grid and sources: the published GEC/GEP/GER (ERRATA table) come out.
    let d = Design::paper();
    let m = Mechanism::from_design(&d);
    let o = workspace::global_indices(&d, &Grid::paper(), Norm::Spectral, Path::Nodes, &NEVER).unwrap();
    for bad in [-0.1, 1.5, f64::NAN] {
        let e = global_indices(&m, &Grid::paper(), Norm::Spectral, Path::Nodes, bad, &NEVER).unwrap_err();
        assert!(e.to_string().starts_with("min_margin = "), "{e}");
    }
    for path in [Path::Nodes, Path::Rows] {
        let gi = global_indices(&m, &Grid::paper(), Norm::Spectral, path, 0.0, &NEVER).unwrap();
        assert_eq!(gi.conditioned, gi.poses);
        assert_eq!(gi.poses, 1059);
        assert_eq!(gi.poses, o.poses);
        for k in 0..2 {
            assert!(
                close(gi.gec[k], o.gec[k], 1e-9)
                    && close(gi.gep[k], o.gep[k], 1e-9)
                    && close(gi.ger[k], o.ger[k], 1e-9)
            );
        }
        assert!(close(gi.mean_lci, o.mean_lci, 1e-9) && close(gi.mean_leci, o.mean_leci, 1e-9));
        assert!((gi.gec[0] - 1.856539).abs() < 5e-7 && (gi.gec[1] - 1.158540).abs() < 5e-7);
    }
}

fn joint(kind: JointKind, range: [f64; 2]) -> Joint {
    Joint { kind, offset: [0.0, 0.0], range }
}

fn limb(base: [f64; 2], joints: Vec<Joint>, branch: i8, locked: Option<(usize, f64)>) -> Limb {
    Limb { base, joints, attach: [0.0, 0.0], actuated: 0, locked, branch, plane: 0, carriage: 0.0 }
}

/// Mechanisms without a closed form here: a PaPa-PaPa, a PP-PP, a PPa-PRR (an R-limb of
/// Table 2) and a PPaPa-PPa with its idle DOF locked.
fn general() -> Vec<Mechanism> {
    let full = [-PI, PI];
    let pa = JointKind::Pa { rod: 100.0, half_bar: 20.0 };
    let papa = Mechanism::new(
        "PaPa-PaPa",
        [
            limb([20.0, 0.0], vec![joint(pa, [0.0, PI]), joint(pa, full)], -1, None),
            limb([175.0, 0.0], vec![joint(pa, [0.0, PI]), joint(pa, full)], 1, None),
        ],
        4.0,
    )
    .unwrap();
    let pp = Mechanism::new(
        "PP-PP",
        [
            limb(
                [0.0, 0.0],
                vec![
                    joint(JointKind::P { angle: 0.0 }, [0.0, 195.0]),
                    joint(JointKind::P { angle: PI / 3.0 }, [0.0, 100.0]),
                ],
                1,
                None,
            ),
            limb(
                [0.0, 0.0],
                vec![
                    joint(JointKind::P { angle: 0.0 }, [0.0, 195.0]),
                    joint(JointKind::P { angle: 2.0 * PI / 3.0 }, [0.0, 100.0]),
                ],
                1,
                None,
            ),
        ],
        4.0,
    )
    .unwrap();
    let mut r2 = joint(JointKind::R, full);
    r2.offset = [100.0, 0.0];
    let prr = Mechanism::new(
        "PPa-PRR",
        [
            limb([0.0, 0.0], vec![joint(JointKind::P { angle: 0.0 }, [0.0, 195.0]), joint(pa, [0.0, PI])], 1, None),
            limb(
                [0.0, 0.0],
                vec![joint(JointKind::P { angle: 0.0 }, [0.0, 195.0]), r2, joint(JointKind::R, full)],
                -1,
                None,
            ),
        ],
        4.0,
    )
    .unwrap();
    // Limb B's link ends at P, the centre of limb A's moving bar: one plane would interfere.
    let mut prr = prr;
    prr.limbs[1].plane = 1;
    let locked = Mechanism::new(
        "PPaPa-PPa",
        [
            limb(
                [0.0, 0.0],
                vec![
                    joint(JointKind::P { angle: 0.0 }, [0.0, 195.0]),
                    joint(pa, [0.0, PI]),
                    joint(JointKind::Pa { rod: 30.0, half_bar: 10.0 }, full),
                ],
                1,
                Some((2, 0.3)),
            ),
            limb([0.0, 0.0], vec![joint(JointKind::P { angle: 0.0 }, [0.0, 195.0]), joint(pa, [0.0, PI])], -1, None),
        ],
        4.0,
    )
    .unwrap();
    vec![papa, pp, prr, locked]
}

fn points() -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for i in 0..6 {
        for j in 1..6 {
            out.push([70.0 + 9.0 * i as f64, 12.0 * j as f64]);
        }
    }
    out
}

#[test]
fn fk_of_ik_returns_the_pose_and_j_matches_finite_differences() {
    for m in general() {
        let mut solved = 0;
        for x in points() {
            let Ok(s) = ik(&m, x, None) else { continue };
            solved += 1;
            let back = fk_newton(&m, &State { x: [x[0] + 0.3, x[1] - 0.2], q: s.q }).expect("FK near the pose");
            assert!((back.x[0] - x[0]).abs() < 1e-9 && (back.x[1] - x[1]).abs() < 1e-9, "{} {x:?}", m.name);
            assert!(fk_all(&m, [s.q[0][0], s.q[1][0]])
                .iter()
                .any(|r| (r.x[0] - x[0]).abs() + (r.x[1] - x[1]).abs() < 1e-8));
            let jac = jacobians(&m, &s);
            if jac.margin() < 1e-3 {
                continue;
            }
            let h = 1e-6;
            for c in 0..2 {
                let mut xp = x;
                let mut xm = x;
                xp[c] += h;
                xm[c] -= h;
                let (sp, sm) = (ik(&m, xp, Some(&s)).unwrap(), ik(&m, xm, Some(&s)).unwrap());
                for r in 0..2 {
                    let a = m.limbs[r].actuated;
                    // J is in mm/mm: an angular actuator's rate times its rod length.
                    let tip = match m.limbs[r].joints[a].kind {
                        JointKind::Pa { rod, .. } => rod,
                        _ => 1.0,
                    };
                    let fd = tip * (sp.q[r][a] - sm.q[r][a]) / (2.0 * h);
                    assert!(
                        (fd - jac.j[r][c]).abs() < 1e-5 * (1.0 + fd.abs()),
                        "{} J[{r}][{c}] {fd} vs {}",
                        m.name,
                        jac.j[r][c]
                    );
                }
            }
        }
        assert!(solved >= 5, "{}: only {solved} poses reached", m.name);
    }
}

#[test]
fn error_jacobian_matches_finite_differences_of_the_fk() {
    for m in general() {
        let n = sources(&m).len();
        for x in points().into_iter().step_by(4) {
            let Ok(s) = ik(&m, x, None) else { continue };
            if jacobians(&m, &s).margin() < 1e-2 {
                continue;
            }
            let mut je = [[0.0; MAX_SOURCES]; 2];
            assert_eq!(error_jacobian(&m, &s, &mut je), Some(n));
            let h = 1e-6;
            for k in 0..n {
                let fk = |sign: f64| {
                    let mut delta = vec![0.0; n];
                    delta[k] = sign * h;
                    let (pm, act) = perturbed(&m, &delta);
                    let mut start = s;
                    for i in 0..2 {
                        start.q[i][m.limbs[i].actuated] += act[i];
                    }
                    fk_newton(&pm, &start).expect("the perturbed mechanism assembles").x
                };
                let (p, q) = (fk(1.0), fk(-1.0));
                for r in 0..2 {
                    let fd = (p[r] - q[r]) / (2.0 * h);
                    assert!(
                        (fd - je[r][k]).abs() < 1e-5 * (1.0 + fd.abs()),
                        "{} source {k} row {r}: {fd} vs {}",
                        m.name,
                        je[r][k]
                    );
                }
            }
        }
    }
}

#[test]
fn rows_equal_nodes_on_a_rail_mechanism() {
    let m = &general()[2];
    let g = Grid::new([0.0, 195.0], [0.0, 100.0], 3.0, [0.5, 0.0]).unwrap();
    let (a, b) = (
        search(m, &g, Norm::Spectral, Path::Rows, &NEVER).unwrap(),
        search(m, &g, Norm::Spectral, Path::Nodes, &NEVER).unwrap(),
    );
    assert_eq!(a.reason, b.reason);
    assert!(a.reason.iter().filter(|&&r| r == 0).count() > 50);
    for (fa, fb) in a.fields.iter().zip(b.fields.iter()) {
        for (u, v) in fa.iter().zip(fb.iter()) {
            assert!((u.is_nan() && v.is_nan()) || close(*u, *v, 1e-9), "{u} vs {v}");
        }
    }
}

#[test]
fn unreachable_points_and_bad_descriptions_are_named() {
    let m = Mechanism::from_design(&Design::paper());
    assert_eq!(ik(&m, [97.5, 120.0], None).unwrap_err(), Reason::REACH_A | Reason::REACH_B);
    // A PP limb has one root, whose determinant's sign its geometry fixes: asked for the other
    // branch, the IK says that it found a root there only.
    let mut flipped = general()[1].clone();
    flipped.limbs[1].branch = -1;
    let r = ik(&flipped, [97.5, 60.0], None).unwrap_err();
    assert_eq!(r, Reason::REACH_B | super::solve::OTHER_BRANCH_B);
    assert!(super::analysis::describe(r).contains("other branch only"));
    // The limbs' circles, centred 250 mm apart with radii 100, do not meet.
    assert!(fk_all(&m, [0.0, 250.0]).is_empty());
    let mut bad = general()[0].clone();
    bad.limbs[1].joints.push(joint(JointKind::P { angle: 0.5 }, [0.0, 10.0]));
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("limb B (PaPaP)") && e.contains("idle DOF"), "{e}");
    bad = general()[0].clone();
    bad.limbs[0].joints[0].kind = JointKind::Pa { rod: -3.0, half_bar: 1.0 };
    assert!(bad.validate().unwrap_err().to_string().starts_with("limb A.joints[0].rod = -3"));
}

#[test]
fn r_limb_margins_are_the_elbow_and_slider_sines() {
    let full = [-PI, PI];
    let pp = limb(
        [0.0, 0.0],
        vec![joint(JointKind::P { angle: 0.0 }, [0.0, 195.0]), joint(JointKind::P { angle: PI / 3.0 }, [0.0, 100.0])],
        1,
        None,
    );
    // RRR: R1 at (175, 0) actuated, links of 100 and 80, R3 at the platform point.
    let (mut r1, mut r2) = (joint(JointKind::R, full), joint(JointKind::R, full));
    r1.offset = [100.0, 0.0];
    r2.offset = [80.0, 0.0];
    let mut rrr = limb([175.0, 0.0], vec![r1, r2, joint(JointKind::R, full)], 1, None);
    rrr.plane = 1;
    // RPP: a lone R at (175, 0), held at 0 by the platform; sliders at 120° (actuated) and 0°.
    let mut rpp = limb(
        [175.0, 0.0],
        vec![
            joint(JointKind::R, full),
            joint(JointKind::P { angle: 2.0 * PI / 3.0 }, [0.0, 150.0]),
            joint(JointKind::P { angle: 0.0 }, [-100.0, 100.0]),
        ],
        1,
        None,
    );
    rpp.actuated = 1;
    rpp.plane = 1;
    let mut checked = 0;
    for (b, want) in [(rrr, "elbow"), (rpp, "sliders")] {
        for branch in [1, -1] {
            let mut b = b.clone();
            b.branch = branch;
            let m = Mechanism::new("test", [pp.clone(), b], 4.0).unwrap();
            let Ok(s) = ik(&m, [110.0, 60.0], None) else { continue };
            let p = super::chain::pose(&m.limbs[1], &s.q[1]);
            let expect = if want == "elbow" {
                // |sin| of the angle between the links R1R2 and R2R3.
                let (c1, c2, e) = (p.origin[0], p.origin[1], p.end);
                let (u, v) = ([c2[0] - c1[0], c2[1] - c1[1]], [e[0] - c2[0], e[1] - c2[1]]);
                (u[0] * v[1] - u[1] * v[0]).abs() / (u[0].hypot(u[1]) * v[0].hypot(v[1]))
            } else {
                (2.0 * PI / 3.0).sin()
            };
            let got = jacobians(&m, &s).limb_margin[1];
            assert!((got - expect).abs() < 1e-12, "{want} branch {branch}: {got} vs {expect}");
            checked += 1;
        }
    }
    // Both RRR elbows reach the point; the RPP has one root, on one branch.
    assert_eq!(checked, 3);
}

#[test]
fn error_sources_must_combine_uniform_sources_with_finite_weights() {
    let mut m = Mechanism::from_design(&Design::paper());
    let n = sources(&m).len();
    let before = m.error_sources.clone();
    let e = set_error_sources(&mut m, vec![("a".into(), vec![(n, 1.0)])]).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("error_sources[\"a\"] = {n}: must combine the {n} uniform sources with finite weights")
    );
    assert!(set_error_sources(&mut m, vec![("a".into(), vec![(0, f64::NAN)])]).is_err());
    let many = (0..=MAX_SOURCES).map(|i| (format!("s{i}"), vec![(0, 1.0)])).collect();
    assert!(set_error_sources(&mut m, many).unwrap_err().to_string().starts_with("error_sources = 33: at most 32"));
    assert_eq!(m.error_sources, before, "a refused list leaves the mechanism as it was");
    set_error_sources(&mut m, vec![("x".into(), vec![(0, 1.0), (1, -1.0)])]).unwrap();
    assert_eq!(m.error_sources.len(), 1);
}

#[test]
fn fk_of_a_huge_actuated_value_is_no_assembly_not_nan() {
    // Newton "converged" on NaN here once (the bindings bound q to ±1e12 too).
    let m = Mechanism::from_design(&Design::paper());
    for act in [[0.0, 2.7e307], [2.7e307, 0.0]] {
        let roots = fk_all(&m, act);
        assert!(roots.iter().all(|r| r.x.iter().chain(r.q.iter().flatten()).all(|v| v.is_finite())), "{act:?}");
    }
    assert!(!fk_all(&m, [66.41101056459325, 153.58898943540675]).is_empty());
}
