//! The whole-body controller on real MuJoCo: Jacobians against finite
//! differences, QP answers against their constraints, and motions.

use focusnbv::control::visibility::visibility_distances;
use focusnbv::goto::{goto_scene, GotoOptions};
use focusnbv::robot::Robot;
use focusnbv::sim::scene::{RobotKind, Scene};
use nalgebra::{DMatrix, Point3, Vector3};

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_q(robot: &Robot, rng: &mut Lcg) -> Vec<f64> {
    let mut q = vec![
        3.0 * rng.next() - 1.5,
        3.0 * rng.next() - 1.5,
        6.0 * rng.next() - 3.0,
    ];
    for &(lo, hi) in &robot.arm_limits {
        q.push(lo + (hi - lo) * (0.1 + 0.8 * rng.next()));
    }
    q
}

fn scene_for(kind: RobotKind) -> (Scene, Robot) {
    goto_scene(&GotoOptions::new(kind, Point3::origin(), Vector3::x())).unwrap()
}

#[test]
fn jacobians_match_finite_differences() {
    let h = 1e-6;
    for kind in [RobotKind::Wheeled, RobotKind::Legged] {
        let (mut scene, robot) = scene_for(kind);
        let mut rng = Lcg(5);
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
            assert!(
                (&fd_p - &st.jp).abs().max() < 1e-6,
                "{kind:?} J_p\n{fd_p}\n{}",
                st.jp
            );
            assert!(
                (&fd_l - &jl).abs().max() < 1e-6,
                "{kind:?} J_l\n{fd_l}\n{jl}"
            );
            assert!(
                (&fd_v - &jv).abs().max() < 1e-5,
                "{kind:?} J_v\n{fd_v}\n{jv}"
            );
            assert!(
                (&fd_ee - &st.ee_sphere.jacobian).abs().max() < 1e-6,
                "{kind:?} EE sphere"
            );
            robot.set_q(&mut scene, &q);
        }
    }
}

#[test]
#[ignore]
fn debug_first_steps() {
    use focusnbv::control::{Controller, ControllerConfig, Task};
    let (mut scene, robot) = scene_for(RobotKind::Wheeled);
    robot.set_home(&mut scene);
    let st = robot.state(&scene);
    println!(
        "q {:?}\ncam {:?} l {:?}",
        st.q.as_slice(),
        st.camera.position,
        st.l
    );
    let c = Controller::new(
        ControllerConfig::default(),
        vec![],
        1.29,
        1.047,
        robot.arm_limits.clone(),
    )
    .unwrap();
    let task = Task {
        position: Point3::new(2.6, 1.5, 0.45),
        direction: Vector3::new(-0.866, -0.5, 0.0),
        focus: None,
    };
    for i in 0..1200 {
        let st = robot.state(&scene);
        let out = c.compute(&st, &task);
        if i % 100 == 0 {
            println!(
                "{i} q {:?} cam {:?} l {:?}",
                st.q.as_slice(),
                st.camera.position,
                st.l
            );
        }
        if i < 2 || i % 100 == 0 {
            println!(
                "err {:.4} qdot {:?} status {:?} viol {}",
                out.error.norm(),
                out.qdot.as_slice(),
                out.status,
                out.qp.max_violation(out.qdot.as_slice())
            );
        }

        robot.command(&mut scene, out.qdot.as_slice());
        for _ in 0..10 {
            scene.data.step();
        }
        scene.data.forward();
    }
}

#[test]
#[ignore]
fn debug_cluttered() {
    use focusnbv::control::{Controller, ControllerConfig, Task};
    use mujoco_rs::prelude::*;
    let mut opts = GotoOptions::new(RobotKind::Wheeled, Point3::new(2.6, -1.5, 0.45), Vector3::new(-0.866, 0.5, 0.0));
    opts.obstacles = focusnbv::sim::scene::cluttered();
    let (mut scene, robot) = goto_scene(&opts).unwrap();
    let solids: Vec<_> = opts.obstacles.iter().map(|o| o.solid()).collect();
    let c = Controller::new(ControllerConfig::default(), solids, 1.29, 1.047, robot.arm_limits.clone()).unwrap();
    let task = Task { position: opts.target, direction: opts.direction, focus: None };
    for i in 0..500 {
        let st = robot.state(&scene);
        let out = c.compute(&st, &task);
        if i % 25 == 0 {
            println!("{i} err {:.3} q {:.2?} ee_d {:?} base_d {:?} base {:?}", out.error.norm(), st.q.as_slice(), out.ee_distance, out.base_distance, st.base_spheres[0].center);
        }
        robot.command(&mut scene, out.qdot.as_slice());
        for _ in 0..10 {
            scene.data.step();
            for con in scene.data.contact().iter() {
                let n1 = scene.model.id_to_name(MjtObjBase::mjOBJ_GEOM, con.geom[0] as usize);
                let n2 = scene.model.id_to_name(MjtObjBase::mjOBJ_GEOM, con.geom[1] as usize);
                if i % 25 == 0 { println!("   contact {:?} {:?} dist {:.3}", n1, n2, con.dist); }
            }
        }
        scene.data.forward();
    }
}
