//! Options given as keyword arguments: each known name read once, with the library's default
//! when absent, and any other name refused with the list of known ones.

use pyo3::conversion::FromPyObjectOwned;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use graspmc::quality::{GwsMethod, GwsParams};

/// The keyword arguments of one call, read option by option.
pub struct Keywords<'py> {
    /// What the options are for, for messages ("learner", "sampler").
    what: &'static str,
    dict: Option<Bound<'py, PyDict>>,
    known: Vec<&'static str>,
}

impl<'py> Keywords<'py> {
    /// The options of `what` in `dict` (None: none given).
    pub fn new(what: &'static str, dict: Option<&Bound<'py, PyDict>>) -> PyResult<Self> {
        Ok(Self {
            what,
            dict: dict.map(|d| d.copy()).transpose()?,
            known: Vec::new(),
        })
    }

    /// The option `name` when given (None is taken as not given).
    pub fn take<T: FromPyObjectOwned<'py>>(&mut self, name: &'static str) -> PyResult<Option<T>> {
        self.known.push(name);
        let Some(dict) = &self.dict else { return Ok(None) };
        let Some(value) = dict.get_item(name)? else {
            return Ok(None);
        };
        dict.del_item(name)?;
        if value.is_none() {
            return Ok(None);
        }
        value.extract::<T>().map(Some).map_err(|error| {
            let error: PyErr = error.into();
            PyTypeError::new_err(format!("{} option `{name}`: {error}", self.what))
        })
    }

    /// Writes the option `name` into `slot` when given.
    pub fn set<T: FromPyObjectOwned<'py>>(&mut self, name: &'static str, slot: &mut T) -> PyResult<()> {
        if let Some(value) = self.take(name)? {
            *slot = value;
        }
        Ok(())
    }

    /// Refuses the options no `take` asked for.
    pub fn finish(self) -> PyResult<()> {
        let Some(dict) = self.dict else { return Ok(()) };
        if let Some((key, _)) = dict.iter().next() {
            return Err(PyTypeError::new_err(format!(
                "unknown {} option `{key}`; the options are {}",
                self.what,
                self.known.join(", ")
            )));
        }
        Ok(())
    }
}

/// The quality's friction model from `friction`, `cone_edges`, `torsional_friction` and
/// `gws_method` (`"fast"` or `"hull"`); the torque reference and scale stay as in `params`.
pub fn read_gws(keywords: &mut Keywords<'_>, params: &mut GwsParams) -> PyResult<()> {
    keywords.set("friction", &mut params.friction)?;
    keywords.set("cone_edges", &mut params.cone_edges)?;
    keywords.set("torsional_friction", &mut params.torsional_friction)?;
    if let Some(method) = keywords.take::<String>("gws_method")? {
        params.method = match method.as_str() {
            "fast" => GwsMethod::Fast,
            "hull" => GwsMethod::Hull,
            other => {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "option `gws_method` is `{other}`; it must be `fast` or `hull`"
                )));
            }
        };
    }
    Ok(())
}
