//! Choosing the inference backend of `ort` at run time.
//!
//! `ort` is built with `alternative-backend`: it links no ONNX Runtime and expects its C API
//! table through [`ort::set_api`], which can be called once per process. Two tables are
//! offered:
//! - [`Backend::Tract`] (default): `ort-tract`, pure Rust, nothing to install;
//! - [`Backend::OnnxRuntime`]: the `libonnxruntime.so.1.31.1` of the PyPI wheel
//!   `onnxruntime==1.31.1`, opened with `libloading`; its `OrtGetApiBase()` gives the table.
//!
//! The first model loaded fixes the backend of the process; asking for another one later is
//! a [`NeuralError::BackendConflict`] (asking for the same one again is fine).

use crate::error::{NeuralError, Result};
use ort::environment::Environment;
use std::ffi::CStr;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Mutex;

/// The environment variable naming the ONNX Runtime library (as `ort` itself uses it).
pub const ORT_DYLIB_ENV: &str = "ORT_DYLIB_PATH";

/// Which implementation of the ONNX Runtime C API runs the graphs.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Backend {
    /// `tract` through `ort-tract`: pure Rust, compiled in, no files needed.
    #[default]
    Tract,
    /// Microsoft's ONNX Runtime, loaded from this shared library at run time.
    OnnxRuntime {
        /// Path of `libonnxruntime.so.1.31.1` (the PyPI wheel's `onnxruntime/capi/`).
        library: PathBuf,
    },
}

impl Backend {
    /// ONNX Runtime from the library named by `ORT_DYLIB_PATH`.
    pub fn onnxruntime_from_env() -> Result<Self> {
        match std::env::var_os(ORT_DYLIB_ENV) {
            Some(p) if !p.is_empty() => Ok(Backend::OnnxRuntime {
                library: PathBuf::from(p),
            }),
            _ => Err(NeuralError::NoLibraryPath),
        }
    }

    /// ONNX Runtime from `library` if given, else from `ORT_DYLIB_PATH`.
    pub fn onnxruntime(library: Option<&Path>) -> Result<Self> {
        match library {
            Some(p) => Ok(Backend::OnnxRuntime {
                library: p.to_path_buf(),
            }),
            None => Self::onnxruntime_from_env(),
        }
    }

    /// The short name: `tract` or `onnxruntime`.
    pub fn name(&self) -> &'static str {
        match self {
            Backend::Tract => "tract",
            Backend::OnnxRuntime { .. } => "onnxruntime",
        }
    }

    /// Whether this backend is ONNX Runtime (sessions then get one intra-op thread).
    pub fn is_onnxruntime(&self) -> bool {
        matches!(self, Backend::OnnxRuntime { .. })
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Backend::Tract => f.write_str("tract"),
            Backend::OnnxRuntime { library } => write!(f, "onnxruntime ({})", library.display()),
        }
    }
}

/// The backend kinds as named on a command line (`tract`, `onnxruntime`); the library path of
/// ONNX Runtime is resolved separately with [`Backend::onnxruntime`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BackendKind {
    /// [`Backend::Tract`].
    #[default]
    Tract,
    /// [`Backend::OnnxRuntime`].
    OnnxRuntime,
}

impl BackendKind {
    /// The backend of this kind; `library` (or `ORT_DYLIB_PATH`) is used for ONNX Runtime.
    pub fn resolve(self, library: Option<&Path>) -> Result<Backend> {
        match self {
            BackendKind::Tract => Ok(Backend::Tract),
            BackendKind::OnnxRuntime => Backend::onnxruntime(library),
        }
    }
}

impl FromStr for BackendKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "tract" => Ok(BackendKind::Tract),
            "onnxruntime" | "ort" => Ok(BackendKind::OnnxRuntime),
            _ => Err(format!(
                "unknown backend {s:?}; expected tract or onnxruntime"
            )),
        }
    }
}

impl fmt::Display for BackendKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            BackendKind::Tract => "tract",
            BackendKind::OnnxRuntime => "onnxruntime",
        })
    }
}

/// The backend installed in this process and its `ort` environment.
struct Active {
    backend: Backend,
    /// Canonical library path (ONNX Runtime only), to compare later requests.
    canonical: Option<PathBuf>,
    env: Environment,
}

static ACTIVE: Mutex<Option<Active>> = Mutex::new(None);

/// The `ort` environment of `backend`, installing the backend on first use.
pub(crate) fn environment(backend: &Backend) -> Result<Environment> {
    let mut active = ACTIVE.lock().unwrap_or_else(|e| e.into_inner());
    let canonical = match backend {
        Backend::Tract => None,
        Backend::OnnxRuntime { library } => Some(canonical_library(library)?),
    };
    if let Some(a) = active.as_ref() {
        let same = match (&a.backend, backend) {
            (Backend::Tract, Backend::Tract) => true,
            (Backend::OnnxRuntime { .. }, Backend::OnnxRuntime { .. }) => a.canonical == canonical,
            _ => false,
        };
        if !same {
            return Err(NeuralError::BackendConflict {
                active: a.backend.to_string(),
                requested: backend.to_string(),
            });
        }
        return Ok(a.env.clone());
    }
    let api = match backend {
        #[cfg(feature = "tract")]
        Backend::Tract => ort_tract::api(),
        #[cfg(not(feature = "tract"))]
        Backend::Tract => {
            return Err(NeuralError::Unavailable(
                "this build of nrr-neural has no tract backend (cargo feature `tract`)".into(),
            ));
        }
        Backend::OnnxRuntime { library } => load_onnxruntime(library)?,
    };
    if !ort::set_api(api) {
        return Err(NeuralError::BackendConflict {
            active: "ort API installed outside nrr-neural".into(),
            requested: backend.to_string(),
        });
    }
    let env = ort::init().with_name("nrr").build()?;
    *active = Some(Active {
        backend: backend.clone(),
        canonical,
        env: env.clone(),
    });
    Ok(env)
}

fn canonical_library(library: &Path) -> Result<PathBuf> {
    std::fs::canonicalize(library).map_err(|e| NeuralError::Library {
        path: library.to_path_buf(),
        message: e.to_string(),
    })
}

/// Opens the ONNX Runtime library and returns its C API table for `ort`'s API version.
///
/// The library stays loaded for the rest of the process (the table points into it).
fn load_onnxruntime(library: &Path) -> Result<ort::sys::OrtApi> {
    let err = |message: String| NeuralError::Library {
        path: library.to_path_buf(),
        message,
    };
    // SAFETY: loading ONNX Runtime runs its initialisers, which have no preconditions.
    let lib = unsafe { libloading::Library::new(library) }.map_err(|e| err(e.to_string()))?;
    type GetApiBase = unsafe extern "C" fn() -> *const ort::sys::OrtApiBase;
    // SAFETY: `OrtGetApiBase` has this signature in every ONNX Runtime release.
    let get_base: libloading::Symbol<GetApiBase> =
        unsafe { lib.get(b"OrtGetApiBase\0") }.map_err(|e| {
            err(format!(
                "no OrtGetApiBase symbol ({e}); is this ONNX Runtime?"
            ))
        })?;
    // SAFETY: see above; the function takes no argument.
    let base = unsafe { get_base() };
    if base.is_null() {
        return Err(err("OrtGetApiBase returned null".into()));
    }
    // SAFETY: `base` is the library's static OrtApiBase.
    let (api, version) = unsafe {
        let base = &*base;
        let version = CStr::from_ptr((base.GetVersionString)())
            .to_string_lossy()
            .into_owned();
        ((base.GetApi)(ort::sys::ORT_API_VERSION), version)
    };
    if api.is_null() {
        return Err(err(format!(
            "ONNX Runtime {version} does not provide C API version {} (too old)",
            ort::sys::ORT_API_VERSION
        )));
    }
    // SAFETY: a non-null table returned by GetApi is valid while the library is loaded, and the
    // library is never unloaded (leaked below).
    let table = unsafe { (*api).clone() };
    std::mem::forget(lib);
    Ok(table)
}
