use nalgebra::Vector4;
use rrss_core::*;
#[test]
fn scratch() {
    let r = Robot::<f64>::default();
    let mv = GateMove::standard(-0.45);
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let legs = GateLegs::plan(&mv, &spec).unwrap();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    let n = 1_000_000;
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        let t = (i as f64) * 0.3 / n as f64;
        let s = plan.state(t);
        acc += s.pose.x;
    }
    println!("state {:?}/eval {acc}", t0.elapsed() / n);
    let t0 = std::time::Instant::now();
    for i in 0..n {
        let t = (i as f64) * 0.3 / n as f64;
        let s = plan.state(t);
        acc += r
            .joint_state(&s.pose, &s.velocity, &s.acceleration)
            .unwrap()
            .qdd[0];
    }
    println!("state+js {:?}/eval {acc}", t0.elapsed() / n);
    let t0 = std::time::Instant::now();
    for i in 0..n {
        let x = Vector4::new((i as f64) * 1e-7, 0.0, -0.45, 0.0);
        acc += r.inverse(&x).unwrap()[0];
    }
    println!("ik {:?}/eval {acc}", t0.elapsed() / n);
    let p = Profile::from_acceleration(Law::corrected345(), 0.3, 25.0, None).unwrap();
    let t0 = std::time::Instant::now();
    for i in 0..n {
        let t = (i as f64) * 0.23 / n as f64;
        acc += p.state(t).a;
    }
    println!("profile {:?}/eval {acc}", t0.elapsed() / n);
}
