//! The all-pairs mobility product v = M F (RPY) at N = 500, 2000, 8000 in
//! the top view (2 free coordinates) and in 3D; throughput in pairs/s.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nadare::mobility::{Mobility, MobilityKind};
use nadare::neighbours::CellList;
use nadare::scenes::starters;
use nadare::state::{Plane, State};
use std::hint::black_box;

fn product(c: &mut Criterion) {
    let mut group = c.benchmark_group("rpy_product");
    group.sample_size(10);
    for plane in [Plane::Top, Plane::ThreeD] {
        for n in [500usize, 2000, 8000] {
            let a = 1e-3;
            // Area fraction 0.3 in the plane; volume fraction ~0.1 in 3D.
            let (pos, radius) = match plane {
                Plane::Top => starters::disk(n, a, 0.05, None, a * (n as f64 / 0.3).sqrt(), 1),
                _ => starters::ball(n, a, 0.05, a * (n as f64 / 0.1).cbrt(), [0.0; 3], 1),
            }
            .unwrap();
            let state = State::from_positions(plane, &pos, radius);
            let f: Vec<f64> = (0..state.coords.len())
                .map(|k| ((k * 7919) % 1000) as f64 * 1e-9)
                .collect();
            let mut v = vec![0.0; f.len()];
            let mut m = Mobility::new(MobilityKind::Rpy, 1.82e-5);
            group.throughput(Throughput::Elements((n * (n - 1)) as u64));
            let (radius, coords) = (&state.radius, &state.coords);
            // The touching pairs come from the force evaluation in a run.
            let mut near = vec![];
            CellList::default().contacts(plane.dims(), coords, radius, 0.0, &mut near);
            group.bench_with_input(BenchmarkId::new(format!("{}/fast", plane.name()), n), &n, |b, _| {
                b.iter(|| m.apply_with_pairs(plane.dims(), radius, black_box(coords), black_box(&f), &near, &mut v))
            });
            if n <= 2000 {
                group.bench_with_input(BenchmarkId::new(format!("{}/plain", plane.name()), n), &n, |b, _| {
                    b.iter(|| m.apply_plain(plane.dims(), radius, black_box(coords), black_box(&f), &mut v))
                });
            }
        }
    }
    group.finish();
}

// Criterion's own plots need system fonts, which a fresh machine lacks.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = product
}
criterion_main!(benches);
