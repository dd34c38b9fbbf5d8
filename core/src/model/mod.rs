//! The physics: parameters, coefficients, equations. Knows nothing of FMI, Zenoh, files or the CLI.

pub mod equations;
pub mod params;
pub mod series;
pub mod switching;
pub mod table;

pub use equations::*;
pub use params::*;
pub use series::{ORDERS, SERIES_ORDER, Series};
pub use switching::{Switch, U_STOP};
pub use table::{Form, MaybeInf, PARAMETERS, ParamId, ParamSpec, ParameterError};
