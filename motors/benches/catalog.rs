//! Benchmarks of the motor folder (issue 24): the load of thrustcurve.org's whole set (2 981
//! files: walk, read, parse, repair, metadata, index; goal <= 300 ms on one core) and the
//! resolution of a name (goal <= 10 µs). Run: `cargo bench -p tipoff-motors`; the folder is
//! `../shared/motors/thrustcurve.org` beside the repository.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};

fn folder() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/motors/thrustcurve.org")
}

fn benches(c: &mut Criterion) {
    let dirs = [folder()];
    let mut group = c.benchmark_group("motor_folder");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    group.bench_function("load_thrustcurve_org", |b| {
        b.iter(|| tipoff_motors::load(black_box(&dirs)).expect("the folder reads"))
    });
    group.finish();

    let catalog = tipoff_motors::load(&dirs)
        .expect("the folder reads")
        .catalog;
    for (label, name) in [
        ("find_designation_with_delay", "K828FJ-6"),
        ("find_manufacturer_and_alias", "CTI 7579M1520-P"),
        ("find_common_name", "H128"),
    ] {
        catalog.find(name, None).expect("resolves");
        c.bench_function(label, |b| {
            b.iter(|| {
                catalog
                    .find(black_box(name), None)
                    .expect("resolves")
                    .designation
                    .len()
            })
        });
    }
}

criterion_group!(catalog, benches);
criterion_main!(catalog);
