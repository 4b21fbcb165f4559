//! The learning environments' engine side: one episode ([`PyEnv`]) and many stepped at once
//! ([`PyVecEnv`]), with the GIL released while they step. `cleansweep.gym` and `cleansweep.pettingzoo`
//! wrap them in Gymnasium's and PettingZoo's classes.

use crate::errors::{config_err, ConfigError};
use crate::run::RunArgs;
use cleansweep_env::env::{EnvInfo, MAX_GAIN};
use cleansweep_env::{ActionKind, Env, EnvError, EnvSpec, VecEnv};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::{Arc, Mutex, MutexGuard};

fn env_err(e: EnvError) -> PyErr {
    match e {
        EnvError::Config(c) => config_err(c),
        EnvError::Spec(m) => ConfigError::new_err(m),
    }
}

fn spec(
    args: &RunArgs,
    action: &str,
    patch: usize,
    time_cost: f64,
    max_steps: u64,
    messages: bool,
) -> PyResult<EnvSpec> {
    let kind = ActionKind::parse(action).ok_or_else(|| {
        ConfigError::new_err(format!(
            "unknown action `{action}`: choose `velocity`, `gains` or `select`"
        ))
    })?;
    Ok(EnvSpec {
        cfg: args.config()?,
        kind,
        patch,
        time_cost,
        max_steps,
        messages,
    })
}

fn info_dict<'py>(py: Python<'py>, i: &EnvInfo, kind: ActionKind) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("action", kind.name())?;
    d.set_item("action_width", i.action_width)?;
    d.set_item("choices", i.choices)?;
    d.set_item("action_names", i.action_names.clone())?;
    d.set_item("percept_names", i.percept_names.clone())?;
    d.set_item("state_names", i.state_names.clone())?;
    d.set_item("patch", i.layout.patch)?;
    d.set_item("messages", i.layout.messages)?;
    d.set_item("offsets", i.layout.offsets().to_vec())?;
    d.set_item("max_speed", i.max_speed)?;
    d.set_item("max_gain", MAX_GAIN)?;
    Ok(d)
}

/// An action array as one flat row of `f32`s for `rows` agents or environments (`noun`), checked for
/// its length and, for `select`, that every choice is one of the operator's (a `Discrete(K)` action
/// outside `0..K` is a policy's mistake, refused rather than clipped; `velocity` and `gains` are
/// clipped to their boxes, as docs/learning.md says).
fn actions(
    a: &PyReadonlyArrayDyn<'_, f32>,
    kind: ActionKind,
    info: &EnvInfo,
    rows: usize,
    noun: &str,
) -> PyResult<Vec<f32>> {
    let want = rows * info.action_width;
    let v: Vec<f32> = a.as_array().iter().copied().collect();
    if v.len() != want {
        return Err(ConfigError::new_err(format!(
            "the actions have {} numbers; {want} were expected",
            v.len()
        )));
    }
    if kind == ActionKind::Select {
        let k = info.choices.unwrap_or(1);
        let chosen = |x: f32| x >= 0.0 && x.fract() == 0.0 && (x as usize) < k;
        if let Some((row, &x)) = v.iter().enumerate().find(|&(_, &x)| !chosen(x)) {
            let which = if rows > 1 {
                format!(" (of {noun} {row})")
            } else {
                String::new()
            };
            return Err(ConfigError::new_err(format!(
                "`select` action {x}{which} is not one of the {k} choices: a whole number in 0..={} ({})",
                k - 1,
                info.action_names.join(", ")
            )));
        }
    }
    Ok(v)
}

/// One episode of a run whose agents a policy steers.
#[pyclass(name = "Env", module = "cleansweep._core")]
pub struct PyEnv {
    spec: Arc<EnvSpec>,
    info: Arc<EnvInfo>,
    /// Behind a lock so that the class can be shared between Python threads (one steps at a time).
    env: Mutex<Env>,
}

#[pymethods]
impl PyEnv {
    #[new]
    #[pyo3(signature = (args, action, patch, time_cost, max_steps, messages))]
    fn new(
        py: Python<'_>,
        args: RunArgs,
        action: &str,
        patch: usize,
        time_cost: f64,
        max_steps: u64,
        messages: bool,
    ) -> PyResult<PyEnv> {
        let spec = spec(&args, action, patch, time_cost, max_steps, messages)?;
        py.detach(|| {
            let info = Arc::new(spec.check()?);
            let spec = Arc::new(spec);
            let env = Env::new(spec.clone(), info.clone(), 0)?;
            Ok(PyEnv {
                spec,
                info,
                env: Mutex::new(env),
            })
        })
        .map_err(env_err)
    }

    /// What the environment offers: action width and names, percept and state names, the layout.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        info_dict(py, &self.info, self.spec.kind)
    }

    /// Start an episode from `seed`; every agent's observation, one row each.
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (spec, info) = (self.spec.clone(), self.info.clone());
        *self.env() = py.detach(|| Env::new(spec, info, seed)).map_err(env_err)?;
        Ok(self.observe(py))
    }

    /// One time unit with `actions` (one row per agent): observations, rewards, terminated, truncated.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions_: PyReadonlyArrayDyn<'py, f32>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f32>>,
        Bound<'py, PyArray1<f64>>,
        bool,
        bool,
    )> {
        let mut env = self.env();
        let n = env.agents();
        let w = self.info.action_width;
        let act = actions(&actions_, self.spec.kind, &self.info, n, "agent")?;
        let e: &mut Env = &mut env;
        let s = py.detach(|| {
            for a in 0..n {
                e.command(a, &act[a * w..(a + 1) * w]);
            }
            e.step()
        });
        drop(env);
        Ok((
            self.observe(py),
            Array1::from(s.rewards).into_pyarray(py),
            s.terminated,
            s.truncated,
        ))
    }

    /// The room now: an `(height, width, 3)` array of `uint8`, `scale` pixels per cell.
    fn render<'py>(&self, py: Python<'py>, scale: usize) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let (h, w, px) = self.env().render(scale.clamp(1, 32));
        Ok(Array3::from_shape_vec((h, w, 3), px)
            .expect("render gives h x w x 3 bytes")
            .into_pyarray(py))
    }

    /// Time units so far, clean cells, cleanable cells.
    fn progress(&self) -> (u64, usize, usize) {
        let env = self.env();
        let o = env.sim().observe();
        (o.t, o.clean_cells, o.cleanable_cells)
    }

    /// Every agent's position.
    fn positions(&self) -> Vec<(f64, f64)> {
        self.env()
            .sim()
            .observe()
            .positions
            .iter()
            .map(|p| (p.x, p.y))
            .collect()
    }
}

impl PyEnv {
    fn env(&self) -> MutexGuard<'_, Env> {
        // a panic while stepping would poison the lock; the episode is still whole, so carry on
        self.env.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn observe<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let env = self.env();
        let (n, d) = (env.agents(), self.info.layout.len());
        let mut obs = vec![0f32; n * d];
        for a in 0..n {
            env.observe(a, &mut obs[a * d..(a + 1) * d]);
        }
        Array2::from_shape_vec((n, d), obs)
            .expect("n x d observations")
            .into_pyarray(py)
    }
}

/// Many single-agent episodes stepped at once in Rust, with next-step autoreset.
#[pyclass(name = "VecEnv", module = "cleansweep._core")]
pub struct PyVecEnv {
    kind: ActionKind,
    info: EnvInfo,
    envs: Mutex<VecEnv>,
}

#[pymethods]
impl PyVecEnv {
    #[new]
    #[pyo3(signature = (args, action, patch, time_cost, max_steps, num_envs, threads))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        args: RunArgs,
        action: &str,
        patch: usize,
        time_cost: f64,
        max_steps: u64,
        num_envs: usize,
        threads: usize,
    ) -> PyResult<PyVecEnv> {
        let spec = spec(&args, action, patch, time_cost, max_steps, false)?;
        let kind = spec.kind;
        let envs = py
            .detach(|| VecEnv::new(spec, num_envs, threads))
            .map_err(env_err)?;
        Ok(PyVecEnv {
            kind,
            info: envs.info().clone(),
            envs: Mutex::new(envs),
        })
    }

    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        info_dict(py, &self.info, self.kind)
    }

    /// Restart every environment, environment `i` from `seeds[i]`; the observations, one row each.
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Vec<u64>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let mut envs = self.envs.lock().unwrap_or_else(|e| e.into_inner());
        let (n, d) = (envs.len(), self.info.layout.len());
        if seeds.len() != n {
            return Err(ConfigError::new_err(format!(
                "{} seeds for {n} environments",
                seeds.len()
            )));
        }
        let e: &mut VecEnv = &mut envs;
        let obs = py
            .detach(|| {
                let mut obs = vec![0f32; n * d];
                e.reset(&seeds, &mut obs).map(|_| obs)
            })
            .map_err(env_err)?;
        Ok(Array2::from_shape_vec((n, d), obs)
            .expect("n x d")
            .into_pyarray(py))
    }

    /// One step of every environment: fresh arrays of observations, rewards, terminated, truncated.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions_: PyReadonlyArrayDyn<'py, f32>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f32>>,
        Bound<'py, PyArray1<f32>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
    )> {
        let mut envs = self.envs.lock().unwrap_or_else(|e| e.into_inner());
        let (n, d) = (envs.len(), self.info.layout.len());
        let act = actions(&actions_, self.kind, &self.info, n, "environment")?;
        let e: &mut VecEnv = &mut envs;
        let (obs, rew, term, trunc) = py
            .detach(|| {
                let mut obs = vec![0f32; n * d];
                let mut rew = vec![0f32; n];
                let mut term = vec![false; n];
                let mut trunc = vec![false; n];
                e.step(&act, &mut obs, &mut rew, &mut term, &mut trunc)
                    .map(|_| (obs, rew, term, trunc))
            })
            .map_err(env_err)?;
        Ok((
            Array2::from_shape_vec((n, d), obs)
                .expect("n x d")
                .into_pyarray(py),
            Array1::from(rew).into_pyarray(py),
            Array1::from(term).into_pyarray(py),
            Array1::from(trunc).into_pyarray(py),
        ))
    }

    /// Environment `i`'s room now, as in `Env.render`.
    fn render<'py>(
        &self,
        py: Python<'py>,
        i: usize,
        scale: usize,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let envs = self.envs.lock().unwrap_or_else(|e| e.into_inner());
        if i >= envs.len() {
            return Err(ConfigError::new_err(format!(
                "no environment {i}: there are {}",
                envs.len()
            )));
        }
        let (h, w, px) = envs.render(i, scale.clamp(1, 32));
        Ok(Array3::from_shape_vec((h, w, 3), px)
            .expect("h x w x 3")
            .into_pyarray(py))
    }
}
