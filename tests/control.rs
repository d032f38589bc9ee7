//! The whole-body controller on real MuJoCo: Jacobians against finite
//! differences, QP answers against their constraints, and motions.

use focusnbv::control::avoidance::obstacle_distance;
use focusnbv::control::visibility::visibility_distances;
use focusnbv::control::{Controller, ControllerConfig, Task};
use focusnbv::geometry::{segment_point_distance, SminCount};
use focusnbv::goto::{self, goto_scene, GotoOptions};
use focusnbv::motion::{self, MotionLimits, Termination, Watch};
use focusnbv::rng::Rng;
use focusnbv::robot::Robot;
use focusnbv::robot::RobotRef;
use focusnbv::sim::scene::{cluttered, Obstacle, Scene};
use nalgebra::{DMatrix, Point3, Vector3};

fn random_q(robot: &Robot, rng: &mut Rng) -> Vec<f64> {
    let mut q = vec![3.0 * rng.uniform() - 1.5, 3.0 * rng.uniform() - 1.5, 6.0 * rng.uniform() - 3.0];
    for &(lo, hi) in &robot.arm_limits {
        q.push(lo + (hi - lo) * (0.1 + 0.8 * rng.uniform()));
    }
    q
}

fn scene_for(kind: &RobotRef) -> (Scene, Robot) {
    goto_scene(&GotoOptions::new(kind.clone(), Point3::origin(), Vector3::x())).unwrap()
}

#[test]
fn jacobians_match_finite_differences() {
    let h = 1e-6;
    for kind in [wheeled(), b1_z1()] {
        let (mut scene, robot) = scene_for(&kind);
        let mut rng = Rng::new(5);
        for _ in 0..8 {
            let q = random_q(&robot, &mut rng);
            robot.set_q(&mut scene, &q);
            let st = robot.state(&scene);
            let jl = st.jl();
            let focus = st.camera.position + st.l * 2.5 + Vector3::new(0.3, -0.2, 0.1);
            let (_, jv) = visibility_distances(&st, &focus, 1.29, 1.047, 0.75);
            let mut fd_p = DMatrix::zeros(3, robot.n);
            let mut fd_l = DMatrix::zeros(3, robot.n);
            let mut fd_v = DMatrix::zeros(4, robot.n);
            let mut fd_ee = DMatrix::zeros(3, robot.n);
            for j in 0..robot.n {
                let mut qp = q.clone();
                qp[j] += h;
                robot.set_q(&mut scene, &qp);
                let a = robot.state(&scene);
                let mut qm = q.clone();
                qm[j] -= h;
                robot.set_q(&mut scene, &qm);
                let b = robot.state(&scene);
                let dp = (a.camera.position - b.camera.position) / (2.0 * h);
                let dl = (a.l - b.l) / (2.0 * h);
                let de = (a.ee_sphere.center - b.ee_sphere.center) / (2.0 * h);
                let (va, _) = visibility_distances(&a, &focus, 1.29, 1.047, 0.75);
                let (vb, _) = visibility_distances(&b, &focus, 1.29, 1.047, 0.75);
                for r in 0..3 {
                    fd_p[(r, j)] = dp[r];
                    fd_l[(r, j)] = dl[r];
                    fd_ee[(r, j)] = de[r];
                }
                for r in 0..4 {
                    fd_v[(r, j)] = (va[r] - vb[r]) / (2.0 * h);
                }
            }
            assert!((&fd_p - &st.jp).abs().max() < 1e-6, "{kind:?} J_p\n{fd_p}\n{}", st.jp);
            assert!((&fd_l - &jl).abs().max() < 1e-6, "{kind:?} J_l\n{fd_l}\n{jl}");
            assert!((&fd_v - &jv).abs().max() < 1e-5, "{kind:?} J_v\n{fd_v}\n{jv}");
            assert!((&fd_ee - &st.ee_sphere.jacobian).abs().max() < 1e-6, "{kind:?} EE sphere");
            // the VFI distances in configuration space: end effector over all
            // joints, base spheres over the base joints
            let solids: Vec<_> = cluttered().iter().map(|o| o.solid()).collect();
            let d_ee = |st: &focusnbv::robot::KinematicState| {
                obstacle_distance(&st.ee_sphere, &solids, 0.03, 0.05, 100.0, SminCount::Nearby).unwrap()
            };
            let d_base = |st: &focusnbv::robot::KinematicState| {
                obstacle_distance(&st.base_spheres[0], &solids, 0.03, 0.05, 100.0, SminCount::Nearby).unwrap()
            };
            let g_ee = d_ee(&st).gradient;
            let g_base = d_base(&st).gradient;
            assert_eq!(g_base.len(), 3);
            for j in 0..robot.n {
                let mut qp = q.clone();
                qp[j] += h;
                robot.set_q(&mut scene, &qp);
                let a = robot.state(&scene);
                let mut qm = q.clone();
                qm[j] -= h;
                robot.set_q(&mut scene, &qm);
                let b = robot.state(&scene);
                let fd = (d_ee(&a).value - d_ee(&b).value) / (2.0 * h);
                assert!((fd - g_ee[j]).abs() < 1e-5, "{kind:?} grad D joint {j}: {fd} vs {}", g_ee[j]);
                if j < 3 {
                    let fd = (d_base(&a).value - d_base(&b).value) / (2.0 * h);
                    assert!((fd - g_base[j]).abs() < 1e-5, "{kind:?} grad D_b joint {j}: {fd} vs {}", g_base[j]);
                }
            }
            robot.set_q(&mut scene, &q);
        }
    }
}

/// A view on the 3 m circle at `deg`, looking at the axis, at the robot's view height.
fn view(kind: &RobotRef, deg: f64) -> (Point3<f64>, Vector3<f64>) {
    let a = deg.to_radians();
    let z = kind.view_height_m;
    (Point3::new(3.0 * a.cos(), 3.0 * a.sin(), z), Vector3::new(-a.cos(), -a.sin(), 0.0))
}

#[test]
fn qp_answers_satisfy_their_constraints() {
    let hfov = 73.8f64.to_radians();
    let vfov = 60f64.to_radians();
    for kind in [wheeled(), b1_z1()] {
        let (mut scene, robot) = scene_for(&kind);
        let solids: Vec<_> = cluttered().iter().map(|o| o.solid()).collect();
        let c = Controller::new(ControllerConfig::default(), solids, hfov, vfov, robot.arm_limits.clone()).unwrap();
        let mut rng = Rng::new(17);
        let mut checked = 0;
        let mut feasible = 0;
        for _ in 0..60 {
            // states around the view ring, near obstacles and the forbidden region
            let a = rng.uniform() * std::f64::consts::TAU;
            let r = 3.45 + 0.3 * rng.uniform();
            let mut q = random_q(&robot, &mut rng);
            q[0] = r * a.cos();
            q[1] = r * a.sin();
            q[2] = a + std::f64::consts::PI + 0.4 * (rng.uniform() - 0.5);
            robot.set_q(&mut scene, &q);
            let st = robot.state(&scene);
            let (p, l) = view(&kind, rng.uniform() * 360.0);
            let focus = Point3::new(rng.uniform() - 0.5, rng.uniform() - 0.5, 0.5 + rng.uniform());
            let task = Task { position: p, direction: l, focus: Some(focus) };
            let (qp, info) = c.build(&st, &task);
            // states already inside an obstacle or the forbidden region can make
            // the QP infeasible (the VFI asks for a retreat faster than the
            // velocity limits): those are the controller's safe-command case
            let forbidden = |s: &focusnbv::robot::Sphere| s.center.coords.xy().norm() - s.radius - 2.75;
            let inside = info.ee_distance.is_some_and(|d| d < 0.0)
                || info.base_distance.is_some_and(|d| d < 0.0)
                || forbidden(&st.ee_sphere) < 0.0
                || st.base_spheres.iter().any(|s| forbidden(s) < 0.0);
            if inside {
                continue;
            }
            feasible += 1;
            let (z, status) = qp.solve().unwrap();
            if !status.accepted() {
                continue; // the controller sends zero velocities then (checked below)
            }
            checked += 1;
            let viol = qp.max_violation(&z);
            assert!(viol < 1e-6, "{kind:?}: constraint violated by {viol}");
            use focusnbv::control::Constraint;
            for g in [
                Constraint::VelocityLimits,
                Constraint::JointLimits,
                Constraint::Visibility,
                Constraint::ForbiddenRegion,
            ] {
                assert!(qp.groups.contains(&g), "{g:?} rows present");
            }
            let out = c.compute(&st, &task);
            assert!(out.qdot.iter().all(|v| v.is_finite()));
            assert!(out.qdot.iter().take(3).all(|v| v.abs() <= 0.1 + 1e-6), "base velocity limit");
        }
        assert!(feasible >= 20, "{kind:?}: only {feasible} states outside every region");
        assert!(checked as f64 >= 0.9 * feasible as f64, "{kind:?}: only {checked} of {feasible} QPs solved");
    }
}

fn reach(kind: &RobotRef, deg: f64, obstacles: Vec<Obstacle>) -> goto::GotoReport {
    let (p, l) = view(kind, deg);
    let mut opts = GotoOptions::new(kind.clone(), p, l);
    opts.obstacles = obstacles;
    goto::run(&opts).unwrap().0
}

#[test]
fn both_robots_reach_targets_in_free_space() {
    for kind in [wheeled(), b1_z1()] {
        for deg in [30.0, -25.0] {
            let r = reach(&kind, deg, vec![]);
            let dist = (Point3::from(r.target) - view(&kind, 0.0).0).norm();
            assert!((1.0..=2.0).contains(&dist));
            assert!(r.stats.converged, "{kind:?} to {deg} deg: {:?}", r.stats.termination);
            assert!(r.stats.final_position_error_m < 0.01);
            assert!(r.stats.final_direction_error < 0.01);
            assert_eq!(r.stats.qp_failures, 0);
            assert!(
                r.stats.max_joint_limit_violation_rad < 1e-3,
                "joint limits: {}",
                r.stats.max_joint_limit_violation_rad
            );
        }
    }
}

#[test]
fn both_robots_detour_around_obstacles_without_contact() {
    for kind in [wheeled(), b1_z1()] {
        let home = kind.home_base;
        // clockwise round the object
        let (p, l) = view(&kind, -30.0);
        // where the base ends without obstacles
        let free = goto::run(&GotoOptions::new(kind.clone(), p, l)).unwrap();
        let end = free.2.q(&free.1);
        // A post on the straight base path, half way. The wheeled base has no
        // room between its path and the forbidden region: the post sits a
        // little inwards and the way round is outwards, which is the fixed
        // sense of the paper's circulation here. The legged base travels
        // farther out: the post sits a little outwards and the way round is
        // inwards (the legged robot circulates round obstacles only).
        let mid = [(home[0] + end[0]) / 2.0, (home[1] + end[1]) / 2.0];
        let r = mid[0].hypot(mid[1]);
        let shift = if kind.name == "wheeled" { -0.1 } else { 0.1 };
        let c = [mid[0] * (r + shift) / r, mid[1] * (r + shift) / r];
        let post = Obstacle::Cylinder { center_xy: c, radius: 0.15, height: 1.2 };
        let sphere = kind.base_spheres[0].radius;
        let straight = segment_point_distance([home[0], home[1]], [end[0], end[1]], c);
        assert!(straight < 0.15 + sphere, "{kind:?}: the straight path collides");
        let mut opts = GotoOptions::new(kind.clone(), p, l);
        opts.obstacles = vec![post];
        let r = goto::run(&opts).unwrap().0;
        assert!(r.stats.converged, "{kind:?}: {:?}, error {}", r.stats.termination, r.stats.final_error);
        assert_eq!(r.stats.robot_obstacle_contacts, 0, "{kind:?}: contacts {:?}", r.stats.contact_pairs);
        assert!(r.stats.min_obstacle_distance_m > 0.0, "{kind:?}: {}", r.stats.min_obstacle_distance_m);
        assert!(
            // measured: the B1 + Z1's base 0.03 m longer
            r.stats.base_travel_m > free.0.stats.base_travel_m + 0.02,
            "{kind:?}: a detour ({} vs {} m)",
            r.stats.base_travel_m,
            free.0.stats.base_travel_m
        );
        // and views across the built-in cluttered scene, with the defaults
        for deg in [60.0, -60.0] {
            let r = reach(&kind, deg, cluttered());
            assert!(r.stats.converged, "{kind:?} to {deg}: {:?}", r.stats.termination);
            assert_eq!(r.stats.robot_obstacle_contacts, 0, "{kind:?} to {deg}: {:?}", r.stats.contact_pairs);
            assert!(r.stats.min_obstacle_distance_m > 0.0);
        }
    }
}

#[test]
fn circulation_gets_the_base_round_a_wide_obstacle() {
    // a wall across the path, away from the object (no forbidden region)
    let wall = Obstacle::Box { center: [3.4, 1.5, 0.5], half: [1.0, 0.1, 0.5], yaw_rad: 0.0 };
    let run = |circulation: bool| {
        let mut opts = GotoOptions::new(wheeled(), Point3::new(3.0, 3.0, 0.45), -Vector3::x());
        opts.obstacles = vec![wall];
        opts.controller.constraints.forbidden_region = false;
        opts.controller.constraints.circulation = circulation;
        // the paper's fixed sense: heading towards a target straight behind the
        // wall, the default's sense flips from step to step and stalls there
        opts.controller.circulation_toward_target = false;
        opts.limits.time_limit_s = 200.0;
        goto::run(&opts).unwrap().0
    };
    let without = run(false);
    assert_eq!(without.stats.termination, Termination::Stalled, "{:?}", without.stats);
    assert!(without.stats.final_position_error_m > 1.0);
    let with = run(true);
    assert!(with.stats.converged, "{:?}", with.stats.termination);
    assert_eq!(with.stats.robot_obstacle_contacts + without.stats.robot_obstacle_contacts, 0);
}

#[test]
fn the_goto_trace_shows_the_circulation_row_the_base_command_keeps() {
    // the wide wall of the test above: the trace names the row's tangent and
    // beta where the base is near it, and the commanded base velocity keeps it
    let wall = Obstacle::Box { center: [3.4, 1.5, 0.5], half: [1.0, 0.1, 0.5], yaw_rad: 0.0 };
    let mut opts = GotoOptions::new(wheeled(), Point3::new(3.0, 3.0, 0.45), -Vector3::x());
    opts.obstacles = vec![wall];
    opts.controller.constraints.forbidden_region = false;
    opts.controller.circulation_toward_target = false;
    opts.limits.time_limit_s = 60.0;
    let mut trace = vec![];
    goto::run_traced(&opts, &Default::default(), &mut trace).unwrap();
    let with_row: Vec<_> = trace.iter().filter(|r| r.circulation_tx.is_some()).collect();
    // within D_0 the row pushes (beta > 0); beyond it, it caps the speed against T
    let pushing = with_row.iter().filter(|r| r.circulation_beta.unwrap() > 0.0).count();
    assert!(pushing > 20 && pushing < with_row.len(), "{pushing} of {}", with_row.len());
    for r in &with_row {
        let (tx, ty, beta) = (r.circulation_tx.unwrap(), r.circulation_ty.unwrap(), r.circulation_beta.unwrap());
        assert!(((tx * tx + ty * ty).sqrt() - 1.0).abs() < 1e-9, "{r:?}");
        assert!(tx * r.base_vx + ty * r.base_vy >= beta - 1e-5, "{r:?}");
    }
    // a row only where the base is within the influence distance of the wall,
    // and none in a QP solved without it
    assert!(trace.iter().all(|r| r.circulation_tx.is_none() || r.base_distance_m.is_some()));
    assert!(trace.iter().filter(|r| r.circulation_dropped).all(|r| r.circulation_tx.is_none()));
}

/// Drives from the home view to the 60 deg view with a focus point that the
/// camera turning to the target direction early would lose; returns per step
/// (position error, smallest plane distance of the focus point).
fn visibility_run(with_constraint: bool) -> Vec<(f64, f64)> {
    // on the object axis: in view at the start and at the target (measured
    // without the constraint: 0.59 m outside a FoV plane on the way)
    visibility_run_to(with_constraint, 60.0, Point3::new(0.0, 0.0, 0.45))
}

fn visibility_run_to(with_constraint: bool, deg: f64, focus: Point3<f64>) -> Vec<(f64, f64)> {
    let kind = wheeled();
    let (p, l) = view(&kind, deg);
    let mut opts = GotoOptions::new(kind.clone(), p, l);
    opts.controller.constraints.visibility = with_constraint;
    let (mut scene, robot) = goto_scene(&opts).unwrap();
    let cam = focusnbv::config::CameraConfig::default();
    let (hfov, vfov) = (cam.hfov_deg().to_radians(), cam.vfov_deg.to_radians());
    let c = Controller::new(opts.controller, vec![], hfov, vfov, robot.arm_limits.clone()).unwrap();
    let mut task = Task { position: p, direction: l, focus: Some(focus) };
    let watch = Watch::new(&scene, 0);
    let mut rec = vec![];
    let stats = motion::drive(&mut scene, &robot, &c, &mut task, &MotionLimits::default(), &watch, |s, t, _| {
        let st = robot.state(s);
        let (d, _) = visibility_distances(&st, &focus, hfov, vfov, 0.0);
        rec.push(((st.camera.position - t.position).norm(), d.iter().cloned().fold(f64::INFINITY, f64::min)));
        Ok(())
    })
    .unwrap();
    if with_constraint {
        assert!(stats.converged, "{:?}", stats.termination);
    }
    rec
}

#[test]
fn the_soft_visibility_constraint_keeps_the_focus_point_in_view() {
    let d_th = ControllerConfig::default().d_th_m;
    let with = visibility_run(true);
    let without = visibility_run(false);
    // without the constraint the point leaves the field of view on the way
    assert!(without.iter().any(|&(e, d)| e > 0.3 && d < 0.0), "the unconstrained run keeps it in view");
    // with it, the point stays d_th inside every FoV plane (5 cm slack), except
    // near the target where lambda_kappa relaxes the constraint
    for &(e, d) in &with {
        if e > 0.3 {
            assert!(d >= d_th - 0.05, "position error {e:.3}: plane distance {d:.3}");
        }
    }
}

#[test]
fn the_legged_trunk_oscillates_and_the_controller_converges() {
    let kind = b1_z1();
    let (p, l) = view(&kind, 25.0);
    let opts = GotoOptions::new(kind.clone(), p, l);
    let (mut scene, robot) = goto_scene(&opts).unwrap();
    let c = Controller::new(opts.controller, vec![], 1.29, 1.047, robot.arm_limits.clone()).unwrap();
    let mut task = Task { position: p, direction: l, focus: None };
    let trunk_z = robot.gait_qpos[0];
    let roll = robot.gait_qpos[1];
    let mut zs = vec![];
    let mut rolls = vec![];
    let watch = Watch::new(&scene, 0);
    let stats = motion::drive(&mut scene, &robot, &c, &mut task, &MotionLimits::default(), &watch, |s, _, r| {
        if r.time_s > 1.0 && r.time_s < 6.0 {
            zs.push(s.data.qpos()[trunk_z]);
            rolls.push(s.data.qpos()[roll]);
        }
        Ok(())
    })
    .unwrap();
    let range = |v: &[f64]| {
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    assert!(range(&zs) > 0.01, "trunk height oscillation {}", range(&zs));
    assert!(range(&rolls) > 0.02, "trunk roll oscillation {}", range(&rolls));
    assert!(stats.converged, "{:?}", stats.termination);
    assert!(stats.max_joint_limit_violation_rad < 1e-3);
}

/// Every 10th candidate view, from home or chained: how each drive ended.
fn sweep(kind: &RobotRef, scene: &str, chained: bool) -> Vec<focusnbv::bench::SweepRow> {
    let opts = focusnbv::bench::SweepOptions { chained, every: 10, focus_center: false, stride: 1 };
    sweep_with(kind, scene, opts)
}

fn sweep_with(kind: &RobotRef, scene: &str, opts: focusnbv::bench::SweepOptions) -> Vec<focusnbv::bench::SweepRow> {
    let obstacles = focusnbv::sim::scene::load_obstacles(scene).unwrap();
    focusnbv::bench::sweep(kind, obstacles, opts, &[], |_| {}).unwrap()
}

#[test]
fn with_the_centre_in_view_both_robots_make_long_trips_round_the_cluttered_scene() {
    // every 10th view in the order k * 7 mod 20: chained trips of 126 deg round
    // the object, as an episode's NBVs are, the object's centre kept in view
    // (the only_visibility method's constraint). Measured: wheeled 20 of 20
    // (12 of 20 with the paper's straight position error: it stalled against
    // the forbidden cylinder or circled the wrong way), the hand-built legged robot 20 of 20 (the B1 + Z1 passes too).
    let opts = focusnbv::bench::SweepOptions { chained: true, every: 10, focus_center: true, stride: 7 };
    for kind in [wheeled(), b1_z1()] {
        let rows = sweep_with(&kind, "cluttered", opts);
        assert_eq!(rows.len(), 20);
        let reached = rows.iter().filter(|r| r.termination == focusnbv::motion::Termination::Converged).count();
        assert!(reached >= 19, "{kind:?}: {reached} of 20: {rows:?}");
        assert_eq!(rows.iter().map(|r| r.contacts).sum::<usize>(), 0, "{kind:?}: {rows:?}");
        // the trips are long: from one view to the next is 126 deg round
        let (a, b) = (rows[0].target, rows[1].target);
        let turn = (a[1].atan2(a[0]) - b[1].atan2(b[0])).abs().to_degrees();
        assert!((turn - 126.0).abs() < 1e-6 || (turn - 234.0).abs() < 1e-6, "{turn}");
    }
}

#[test]
fn a_view_straight_across_the_object_is_reached_with_the_centre_in_view() {
    // from home (camera at (3, 0), facing the axis) to the view opposite: the
    // straight position error points through the forbidden cylinder with no
    // component along it, and the visibility constraint holds the camera's
    // turn; with the paper's error the camera stood pressed against the
    // cylinder (stalled after 17 s, 5.87 m short)
    let mut opts = GotoOptions::new(wheeled(), Point3::new(-3.0, 0.0, 0.45), Vector3::x());
    opts.focus = Some(Point3::new(0.0, 0.0, 0.45));
    let (r, _, _) = goto::run(&opts).unwrap();
    assert_eq!(r.stats.termination, focusnbv::motion::Termination::Converged, "{:?}", r.stats);
    assert!(r.stats.final_position_error_m < 0.01 && r.stats.final_direction_error < 0.01);
    // the centre stayed in the real field of view on the way
    assert!(r.stats.min_visibility_distance_m.unwrap() > 0.0, "{:?}", r.stats);
    let mut paper = opts.clone();
    paper.controller.task_path_round_cylinder = false;
    paper.limits.time_limit_s = 60.0;
    let (p, _, _) = goto::run(&paper).unwrap();
    assert_ne!(p.stats.termination, focusnbv::motion::Termination::Converged, "{:?}", p.stats);
    assert!(p.stats.final_position_error_m > 5.0, "{:?}", p.stats);
}

#[test]
fn both_robots_reach_every_tenth_view_of_the_free_scene_from_home_and_chained() {
    for kind in [wheeled(), b1_z1()] {
        for chained in [false, true] {
            let rows = sweep(&kind, "free", chained);
            assert_eq!(rows.len(), 20);
            for r in &rows {
                assert_eq!(
                    r.termination,
                    focusnbv::motion::Termination::Converged,
                    "{kind:?} chained {chained}: {r:?}"
                );
                assert!(r.position_error_m < 0.01 && r.direction_error < 0.01, "{kind:?}: {r:?}");
                assert_eq!(r.contacts, 0);
            }
        }
    }
}

#[test]
fn in_the_cluttered_scene_the_robots_touch_nothing_and_reach_nearly_every_view() {
    for kind in [wheeled(), b1_z1()] {
        for chained in [false, true] {
            let rows = sweep(&kind, "cluttered", chained);
            let reached = rows.iter().filter(|r| r.termination == focusnbv::motion::Termination::Converged).count();
            // measured: 19 or 20 of 20 (wheeled view 10 next to the 15 deg box
            // and the hand-built legged robot's view 90 stall from home, the B1 + Z1 200 of 200 in bench sweep); see docs/controller.md
            assert!(reached >= 19, "{kind:?} chained {chained}: {reached} of 20: {rows:?}");
            assert_eq!(rows.iter().map(|r| r.contacts).sum::<usize>(), 0, "{kind:?}: {rows:?}");
        }
    }
}

#[test]
fn in_seeded_cluttered_layouts_both_robots_touch_nothing_and_reach_nearly_every_view_chained() {
    for kind in [wheeled(), b1_z1()] {
        for scene in ["cluttered:1", "cluttered:2"] {
            let rows = sweep(&kind, scene, true);
            let reached = rows.iter().filter(|r| r.termination == focusnbv::motion::Termination::Converged).count();
            // measured over all 200 views chained: wheeled 200 and 200, the hand-built legged robot 195 and 195
            assert!(reached >= 18, "{kind:?} {scene}: {reached} of 20: {rows:?}");
            assert_eq!(rows.iter().map(|r| r.contacts).sum::<usize>(), 0, "{kind:?} {scene}: {rows:?}");
        }
    }
}

/// A stop request (Ctrl-C, SIGTERM) ends a goto with an error and its trace written, no report.
#[test]
fn a_stopped_goto_writes_its_trace_and_no_report() {
    let opts = GotoOptions::new(wheeled(), Point3::new(2.0, 0.0, 0.45), Vector3::new(-1.0, 0.0, 0.0));
    let dir = tempfile::tempdir().unwrap();
    let stop = std::sync::atomic::AtomicBool::new(true);
    let e = focusnbv::goto::run_to_dir(&opts, dir.path(), &stop).unwrap_err();
    assert!(e.to_string().contains("interrupted"), "{e}");
    assert!(dir.path().join("trace.csv").exists());
    assert!(!dir.path().join("goto.json").exists());
}

#[test]
fn a_target_inside_the_forbidden_cylinder_is_reported_unreachable_with_its_residual() {
    let mut opts = GotoOptions::new(wheeled(), Point3::new(2.0, 0.0, 0.45), Vector3::new(-1.0, 0.0, 0.0));
    opts.limits.time_limit_s = 30.0;
    let dir = tempfile::tempdir().unwrap();
    let r = focusnbv::goto::run_to_dir(&opts, dir.path(), &Default::default()).unwrap();
    assert_eq!(r.stats.termination, focusnbv::motion::Termination::Unreachable, "{:?}", r.stats);
    assert!(r.stats.unreachable.as_deref().unwrap().contains("forbidden"));
    // the camera stops at the cylinder (2.75 m + its 0.12 m sphere): 0.87 m short
    assert!((r.stats.final_position_error_m - 0.87).abs() < 0.05, "{}", r.stats.final_position_error_m);
    // trace.csv: one row per control step and the final one, ending where goto.json does
    let mut csv = csv::Reader::from_path(dir.path().join("trace.csv")).unwrap();
    let head = csv.headers().unwrap().clone();
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = csv.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), r.stats.control_steps + 1);
    let last = rows.last().unwrap();
    let e: f64 = last[col("position_error_m")].parse().unwrap();
    assert!((e - r.stats.final_position_error_m).abs() < 1e-9);
    let x: f64 = last[col("camera_x")].parse().unwrap();
    assert!((x - r.final_position[0]).abs() < 1e-9, "{x} {:?}", r.final_position);
    // no focus point: no visibility distance
    assert!(last[col("visibility_min_m")].is_empty());
}

#[test]
fn a_sweep_stride_must_be_coprime_with_the_views_swept() {
    let opts = focusnbv::bench::SweepOptions { chained: true, every: 10, focus_center: false, stride: 4 };
    let e = focusnbv::bench::sweep(&wheeled(), vec![], opts, &[], |_| {}).unwrap_err().to_string();
    assert!(e.contains("--stride 4") && e.contains("coprime with the 20 views"), "{e}");
}

#[test]
fn the_turn_target_steps_towards_the_goal_and_breaks_the_180_degree_saddle() {
    use focusnbv::control::turn_target;
    let l = Vector3::new(-1.0, 0.0, 0.0);
    // within the step: the goal itself
    let d = Vector3::new(-1.0, 1.0, 0.0).normalize();
    assert_eq!(turn_target(&l, &d, std::f64::consts::FRAC_PI_2), d);
    // exactly opposite: a level turn by the step, about world z
    let t = turn_target(&l, &Vector3::new(1.0, 0.0, 0.0), std::f64::consts::FRAC_PI_2);
    assert!((t.norm() - 1.0).abs() < 1e-12 && t.z.abs() < 1e-12 && t.dot(&l).abs() < 1e-12, "{t:?}");
    // otherwise by the step towards the goal, in their plane
    let d = Vector3::new(0.8, 0.6, 0.0);
    let t = turn_target(&l, &d, 0.5);
    assert!((t.dot(&l).acos() - 0.5).abs() < 1e-9 && t.cross(&l).dot(&d.cross(&l)) > 0.0);
}

#[test]
fn a_qp_made_infeasible_by_the_circulation_is_solved_without_it() {
    // where a chained sweep of `cluttered:1` wedged the wheeled robot: the base
    // against a box, the camera 1 cm from the forbidden cylinder; the
    // circulation asks 0.035 m/s towards the cylinder, more than the camera's
    // VFI and the arm's speed limits leave (every QP infeasible: zero commands
    // for the rest of the sweep). The yaw is as the sweep left it, 53 turns on.
    let obstacles = focusnbv::sim::scene::load_obstacles("cluttered:1").unwrap();
    let target = Point3::new(2.121, 2.121, 0.45);
    let mut opts = GotoOptions::new(wheeled(), target, Vector3::new(-1.0, -1.0, 0.0));
    opts.obstacles = obstacles.clone();
    opts.start = Some(vec![0.219, -3.385, 334.495, 0.157, 0.656, 0.706, 0.787, 0.0]);
    let (mut scene, robot) = goto_scene(&opts).unwrap();
    scene.data.forward();
    let solids = obstacles.iter().map(|o| o.solid()).collect();
    let c = motion::controller_for(&robot, opts.controller, solids, &opts.camera).unwrap();
    let st = robot.state(&scene);
    let task = Task { position: target, direction: Vector3::new(-1.0, -1.0, 0.0).normalize(), focus: None };
    let (qp, _) = c.build(&st, &task);
    assert!(qp.groups.contains(&focusnbv::control::Constraint::Circulation));
    assert_eq!(qp.solve().unwrap().1, focusnbv::control::qp::QpStatus::Infeasible);
    let out = c.compute(&st, &task);
    assert!(out.status.accepted() && out.circulation_dropped, "{:?}", out.status);
    // the answer keeps every other row (VFIs, limits)
    let x: Vec<f64> = out.qdot.iter().cloned().collect();
    assert!(qp.without(focusnbv::control::Constraint::Circulation).max_violation(&x) < 1e-6);
    assert!(out.qdot.norm() > 1e-3, "{:?}", out.qdot);
    // and the robot drives out and on to the view
    let r = goto::run(&opts).unwrap().0;
    assert_eq!(r.stats.termination, Termination::Converged, "{:?}", r.stats);
    assert!(r.stats.circulation_dropped > 0);
}

#[test]
fn the_base_settles_at_a_view_next_to_an_obstacle_as_the_circulation_fades() {
    // view 153 of `cluttered:1` from home: the hand-built legged trunk ends within the
    // circulation's D_0 of a box; with the paper's beta everywhere the row
    // asks 0.043 m/s along the box at the view and the camera circles 1 cm
    // short until the time limit
    let obstacles = focusnbv::sim::scene::load_obstacles("cluttered:1").unwrap();
    let target = Point3::new(0.0, -3.0, 0.8);
    let direction = Vector3::new(0.0, 0.866_025_4, 0.5);
    let run = |fades: bool| {
        let mut opts = GotoOptions::new(legged_handbuilt(), target, direction);
        opts.obstacles = obstacles.clone();
        opts.controller.circulation_fades_near_target = fades;
        opts.limits.time_limit_s = 120.0;
        goto::run(&opts).unwrap().0
    };
    let faded = run(true);
    assert_eq!(faded.stats.termination, Termination::Converged, "{:?}", faded.stats);
    assert_eq!(faded.stats.robot_obstacle_contacts, 0);
    let paper = run(false);
    assert_eq!(paper.stats.termination, Termination::TimeLimit, "{:?}", paper.stats);
    assert!(paper.stats.final_position_error_m < 0.05, "{:?}", paper.stats);
}

#[test]
fn the_near_target_fade_is_one_beyond_a_metre_and_quadratic_within() {
    use focusnbv::control::near_target_fade;
    assert_eq!(near_target_fade(3.0), 1.0);
    assert_eq!(near_target_fade(1.0), 1.0);
    assert!((near_target_fade(0.5) - 0.25).abs() < 1e-12);
    assert_eq!(near_target_fade(0.0), 0.0);
}

#[test]
fn the_legged_arm_is_kept_off_its_yaw_limit_on_chained_trips() {
    // where a 10-NBV no_path episode in the cluttered scene left the hand-built
    // legged robot after its eighth NBV (view 181, `final_q` in steps.csv): the arm's
    // first joint at its -150 deg limit; to view 85, 157 deg round. Without
    // the posture term the camera cannot swing round (the trunk may not turn
    // for the obstacles and the cylinder): 2.9 m short at the time limit
    let obstacles = focusnbv::sim::scene::load_obstacles("cluttered").unwrap();
    let target = Point3::new(-2.673_019_6, 1.361_971_5, 0.8);
    let direction = Vector3::new(0.891_006_5, -0.453_990_5, 0.0);
    let run = |posture: f64| {
        let mut opts = GotoOptions::new(legged_handbuilt(), target, direction);
        opts.obstacles = obstacles.clone();
        opts.start =
            Some(vec![2.029223, -2.434040, 13.027391, -2.617733, 0.184268, -2.839051, -0.498358, -1.004547, 0.0]);
        opts.controller.posture_weight = posture;
        opts.limits.time_limit_s = 150.0;
        goto::run(&opts).unwrap().0
    };
    let default = GotoOptions::new(legged_handbuilt(), target, direction).controller.posture_weight;
    let held = run(default);
    assert_eq!(held.stats.termination, Termination::Converged, "{:?}", held.stats);
    assert_eq!(held.stats.robot_obstacle_contacts, 0);
    let free = run(0.0);
    assert!(free.stats.final_position_error_m > 1.0, "{:?}", free.stats);
}

#[test]
fn a_held_circulation_sense_gets_the_base_past_an_obstacle_straight_in_the_way() {
    // where a chained sweep of `cluttered:1` with the centre in view left the
    // wheeled robot (view 91, its `final_q`) and the trip to view 169: a box
    // straight along the base's way, between it and the view; the sense
    // chosen afresh flips at every step there, and the base stood still
    let obstacles = focusnbv::sim::scene::load_obstacles("cluttered:1").unwrap();
    let target = Point3::new(1.361_971_5, -2.673_019_6, 0.45);
    let direction = Vector3::new(-0.393_167_3, 0.771_634_3, -0.5);
    let run = |hold: f64| {
        let mut opts = GotoOptions::new(wheeled(), target, direction);
        opts.obstacles = obstacles.clone();
        opts.focus = Some(Point3::new(0.0, 0.0, 0.45));
        opts.start = Some(vec![-3.190177, 0.972305, 476.805712, 0.925594, -0.302265, 1.357071, 0.517844, -0.507885]);
        opts.controller.circulation_sense_hold = hold;
        opts.limits.time_limit_s = 150.0;
        goto::run(&opts).unwrap().0
    };
    let held = run(GotoOptions::new(wheeled(), target, direction).controller.circulation_sense_hold);
    assert_eq!(held.stats.termination, Termination::Converged, "{:?}", held.stats);
    assert_eq!(held.stats.robot_obstacle_contacts, 0);
    let afresh = run(0.0);
    assert!(afresh.stats.final_position_error_m > 1.0, "{:?}", afresh.stats);
}

/// A start configuration is the user's (`goto --start`): a NaN or a base far away is
/// refused, naming the value; a joint past its limit is allowed (the test below).
#[test]
fn a_start_with_a_nan_or_a_base_far_away_is_an_input_error() {
    let (target, direction) = view(&wheeled(), 20.0);
    let mut opts = GotoOptions::new(wheeled(), target, direction);
    let (scene, robot) = goto_scene(&opts).unwrap();
    let q: Vec<f64> = robot.q(&scene).iter().cloned().collect();
    for (k, v, want) in [(4, f64::NAN, "value 5 is NaN"), (3, f64::INFINITY, "value 4 is inf"), (0, 1e7, "within 50 m")]
    {
        let mut start = q.clone();
        start[k] = v;
        opts.start = Some(start);
        match goto_scene(&opts) {
            Err(e) => assert!(e.is_input() && e.to_string().contains(want), "{e}"),
            Ok(_) => panic!("start value {k} = {v} was accepted"),
        }
    }
}

#[test]
fn a_start_past_a_joint_limit_is_driven_back_by_the_relaxed_qp() {
    // the wheeled arm's second joint 0.35 rad past its upper limit: its limit
    // row asks qdot <= -0.35 rad/s, the velocity limit allows -0.1, so the QP
    // is infeasible and, unrelaxed, commanded zero velocities at every step
    let (target, direction) = view(&wheeled(), 20.0);
    let mut opts = GotoOptions::new(wheeled(), target, direction);
    let (scene, robot) = goto_scene(&opts).unwrap();
    let hi = robot.arm_limits[1].1;
    let mut start: Vec<f64> = robot.q(&scene).iter().cloned().collect();
    start[4] = hi + 0.35;
    opts.start = Some(start.clone());
    let (mut scene, robot) = goto_scene(&opts).unwrap();
    scene.data.forward();
    let c = motion::controller_for(&robot, opts.controller, vec![], &opts.camera).unwrap();
    let st = robot.state(&scene);
    assert!((st.q[4] - (hi + 0.35)).abs() < 1e-9);
    let task = Task { position: target, direction: direction.normalize(), focus: None };
    let (qp, _) = c.build(&st, &task);
    assert_eq!(qp.solve().unwrap().1, focusnbv::control::qp::QpStatus::Infeasible);
    let out = c.compute(&st, &task);
    assert!(out.status.accepted(), "{:?}", out.status);
    assert_eq!(out.relaxed_rows, 1, "only the violated limit row is relaxed");
    // back towards the limit as fast as the velocity limit allows, every other
    // row held (the velocity limits among them)
    assert!((out.qdot[4] + 0.1).abs() < 1e-4, "{}", out.qdot[4]);
    let x: Vec<f64> = out.qdot.iter().cloned().collect();
    let limit_row = |r: &Vec<f64>, b: f64| r[4] > 0.5 && b < 0.0;
    for (r, &b) in qp.a.iter().zip(&qp.b) {
        let v: f64 = r.iter().zip(&x).map(|(a, z)| a * z).sum();
        if limit_row(r, b) {
            assert!(v <= 1e-9, "the relaxed row lets the joint go no further out: {v}");
        } else {
            assert!(v <= b + 1e-6, "row {r:?}: {v} > {b}");
        }
    }
    // and the robot drives on to the view
    let r = goto::run(&opts).unwrap().0;
    assert_eq!(r.stats.termination, Termination::Converged, "{:?}", r.stats);
    assert!(r.stats.qp_relaxed_steps > 0 && r.stats.qp_failures == 0, "{:?}", r.stats);
}

#[test]
fn the_relaxed_qp_is_feasible_at_rest_and_never_softens_a_row_that_holds() {
    use focusnbv::control::qp::{Qp, QpStatus};
    use focusnbv::control::Constraint;
    // z in R^2: a violated VFI asking z0 >= 0.5, a velocity limit |z0| <= 0.1,
    // a VFI that holds (z1 <= 0.2) and a cost pulling z1 to 1
    let mut qp = Qp::new(2);
    qp.p[(0, 0)] = 2.0;
    qp.p[(1, 1)] = 2.0;
    qp.q[1] = -2.0;
    qp.push(vec![-1.0, 0.0], -0.5, Constraint::EeObstacles);
    qp.push(vec![1.0, 0.0], 0.1, Constraint::VelocityLimits);
    qp.push(vec![-1.0, 0.0], 0.1, Constraint::VelocityLimits);
    qp.push(vec![0.0, 1.0], 0.2, Constraint::BaseObstacles);
    qp.push(vec![f64::NAN, 0.0], 1.0, Constraint::EeObstacles);
    assert_eq!(qp.dropped, 1, "the non-finite row is counted");
    assert_eq!(qp.solve().unwrap().1, QpStatus::Infeasible);
    let (r, k) = qp.relaxed(&focusnbv::control::SAFETY_GROUPS, focusnbv::control::RELAXATION_WEIGHT);
    assert_eq!(k, 1);
    let (z, status) = r.solve().unwrap();
    assert!(status.accepted());
    // out of the margin at the velocity limit; the row that held still holds
    assert!((z[0] - 0.1).abs() < 1e-5 && z[1] <= 0.2 + 1e-6 && z[1] > 0.19, "{z:?}");
    // the slack covers the rest of the violation and no more
    assert!((z[2] - 0.4).abs() < 1e-5, "{z:?}");
}

fn wheeled() -> RobotRef {
    focusnbv::robot::RobotSpec::load("wheeled").unwrap()
}

fn b1_z1() -> RobotRef {
    focusnbv::robot::RobotSpec::load("b1_z1").unwrap()
}

/// The hand-built legged robot the B1 + Z1 replaced, kept as a fixture for
/// the two cases measured on it (`tests/fixtures/robots`).
fn legged_handbuilt() -> RobotRef {
    focusnbv::robot::RobotSpec::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/robots/legged_handbuilt.toml"
    ))
    .unwrap()
}
