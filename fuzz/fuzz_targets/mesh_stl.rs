#![no_main]

use graspmc::geometry::MeshFormat;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = graspmc_fuzz::mesh(data, MeshFormat::Stl);
});
