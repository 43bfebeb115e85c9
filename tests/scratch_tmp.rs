use nalgebra::Vector4;
use rrss_core::plan::belt::{Belt, Item, MoveSpec, PickSpec};
use rrss_core::plan::cell::{simulate, Cell, Outcome};
use rrss_core::*;
#[test]
fn sweep() {
    let robot = Robot::default();
    let places = [Vector4::new(0.0, 0.12, -0.45, 0.0)];
    let leg = MoveSpec {
        spec: GateSpec::uniform(Law::corrected345(), 20.0),
        k_mix: 0.9,
        lift: 0.025,
    };
    let limits = ArmLimits {
        torque_max: Some(3.8),
        ..ArmLimits::default()
    };
    for rate in [120.0, 200.0] {
        for speed in [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0] {
            let cell = Cell {
                belt: Belt {
                    direction: [1.0, 0.0],
                    speed,
                    window_start: -0.1,
                    window_end: 0.1,
                },
                home: places[0],
                places: &places,
                pick: PickSpec {
                    approach: leg,
                    retreat: leg,
                    grip: 0.02,
                },
                release: 0.02,
                limits,
            };
            let mut rng = rrss_tests::Rng::new(1);
            let gap = 60.0 / rate;
            let mut t = 0.0;
            let items: Vec<Item<f64>> = (0..400)
                .map(|_| {
                    t += gap * rng.range(0.5, 1.5);
                    Item {
                        pose: Vector4::new(-0.3, rng.range(-0.04, 0.04), -0.45, 0.0),
                        latch: t,
                    }
                })
                .collect();
            let mut why = std::collections::BTreeMap::new();
            let r = simulate(&robot, &cell, &items, |_, o| {
                if let Outcome::Missed(e) = o {
                    *why.entry(e.to_string()).or_insert(0) += 1;
                }
            })
            .unwrap();
            println!(
                "rate {rate} speed {speed}: {:.1} picks/min, missed {} ({:?}) util {:.2?}",
                r.picks_per_minute, r.missed, why, r.utilization
            );
        }
    }
}
