//! Planning a motion law and evaluating (s, v, a) at a time, f32 and f64.

use criterion::{criterion_group, criterion_main, Criterion};
use rrss_core::{Law, Profile, Real};
use std::hint::black_box;

fn bench_scalar<T: Real>(c: &mut Criterion, tag: &str) {
    let law = Law::<T>::corrected345();
    let (l, a): (T, T) = (nalgebra::convert(0.3), nalgebra::convert(25.0));
    c.bench_function(&format!("law/plan/345-corrected/{tag}"), |b| {
        b.iter(|| Profile::from_acceleration(black_box(law), black_box(l), black_box(a), None))
    });
    c.bench_function(&format!("law/plan/modified-trapezoid/{tag}"), |b| {
        b.iter(|| {
            Profile::from_acceleration(
                black_box(Law::<T>::ModifiedTrapezoid),
                black_box(l),
                black_box(a),
                None,
            )
        })
    });
    let p = Profile::from_acceleration(law, l, a, None).unwrap();
    // 97 times spread over the move, so every segment is visited.
    let times: Vec<T> = (0..97)
        .map(|i| p.duration() * nalgebra::convert(i as f64 / 96.0))
        .collect();
    c.bench_function(&format!("law/eval/345-corrected/{tag}"), |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % times.len();
            let m = p.state(black_box(times[i]));
            (m.s, m.v, m.a)
        })
    });
}

fn laws(c: &mut Criterion) {
    bench_scalar::<f64>(c, "f64");
    bench_scalar::<f32>(c, "f32");
}

criterion_group!(benches, laws);
criterion_main!(benches);
