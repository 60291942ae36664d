#![no_main]

use graspmc::geometry::MeshFormat;

libfuzzer_sys::fuzz_target!(
    // libfuzzer-sys's panic hook aborts on every panic, caught or not. mesh-loader panics on
    // some malformed COLLADA and graspmc catches those panics as errors (`TriangleMesh::load`),
    // so this target runs without the hook: a panic that escapes graspmc still aborts, in
    // libfuzzer-sys's own check of the target.
    init: std::panic::set_hook(Box::new(|_| {})),
    |data: &[u8]| {
        let _ = graspmc_fuzz::mesh(data, MeshFormat::Collada);
    }
);
