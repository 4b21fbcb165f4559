//! One exception tree for every engine error: `CleansweepError` > `BehaviorError`, `ConfigError`,
//! `WorldError`, mapped once from the Rust error enums. Their module is `cleansweep`, where the package
//! exports them, so that they pickle (a failed run's error crosses a process pool or a Ray worker).

use cleansweep_sim::ConfigError as SimConfigError;
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::PyErr;

create_exception!(
    cleansweep,
    CleansweepError,
    PyException,
    "Base of every cleansweep error."
);
create_exception!(
    cleansweep,
    BehaviorError,
    CleansweepError,
    "A behavior (assemblage) is malformed."
);
create_exception!(
    cleansweep,
    ConfigError,
    CleansweepError,
    "A run's configuration is invalid."
);
create_exception!(
    cleansweep,
    WorldError,
    CleansweepError,
    "A world is invalid."
);

pub fn config_err(e: SimConfigError) -> PyErr {
    match e {
        SimConfigError::Behavior(b) => BehaviorError::new_err(b.to_string()),
        SimConfigError::World(w) => WorldError::new_err(w.to_string()),
        other => ConfigError::new_err(other.to_string()),
    }
}

pub fn build_err(e: cleansweep_behavior::BuildError) -> PyErr {
    BehaviorError::new_err(e.to_string())
}
