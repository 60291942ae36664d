//! `graspmc._native`: the Python module of graspmc, a translation layer over the Rust core
//! as `src/ffi` is for C (docs/design.md, "The Python layer"). Arrays come in as anything numpy
//! reads and go out as numpy arrays; library errors are `GraspmcError` with the library's
//! message (`InvalidArgument`, also a `ValueError`, for input the library refused); an
//! exception a Python callback raises comes out of the call that ran the callback. Long calls
//! release the GIL.

mod convert;
mod evaluator;
mod learner;
mod model;
mod options;
mod pose;
mod sampler;

use pyo3::prelude::*;

#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("GraspmcError", py.get_type::<convert::GraspmcError>())?;
    // A refused argument is both a library error and a ValueError.
    let builtins = py.import("builtins")?;
    let invalid = builtins.getattr("type")?.call1((
        "InvalidArgument",
        (
            py.get_type::<convert::GraspmcError>(),
            py.get_type::<pyo3::exceptions::PyValueError>(),
        ),
        pyo3::types::PyDict::new(py),
    ))?;
    invalid.setattr("__module__", "graspmc")?;
    invalid.setattr(
        "__doc__",
        "An argument the graspmc library refused; the message says why.",
    )?;
    module.add("InvalidArgument", invalid)?;
    module.add("STATUS_NAMES", evaluator::STATUS_NAMES.to_vec())?;
    module.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    module.add_class::<model::Gripper>()?;
    module.add_class::<model::Object>()?;
    module.add_class::<evaluator::Evaluator>()?;
    module.add_class::<evaluator::Evaluation>()?;
    module.add_class::<evaluator::Evaluations>()?;
    module.add_class::<evaluator::Demonstrations>()?;
    module.add_class::<learner::Learner>()?;
    module.add_class::<sampler::Sampler>()?;
    module.add_function(wrap_pyfunction!(evaluator::demonstrate, module)?)?;
    module.add_function(wrap_pyfunction!(evaluator::gws_quality, module)?)?;
    module.add_function(wrap_pyfunction!(pose::pose_compose, module)?)?;
    module.add_function(wrap_pyfunction!(pose::pose_inverse, module)?)?;
    module.add_function(wrap_pyfunction!(pose::pose_transform_point, module)?)?;
    module.add_function(wrap_pyfunction!(pose::pose_to_matrix, module)?)?;
    module.add_function(wrap_pyfunction!(pose::pose_from_matrix, module)?)?;
    module.add_function(wrap_pyfunction!(pose::pose_to_dual_quaternion, module)?)?;
    module.add_function(wrap_pyfunction!(pose::pose_from_dual_quaternion, module)?)?;
    Ok(())
}
