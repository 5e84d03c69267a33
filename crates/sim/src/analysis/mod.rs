//! Linear analysis of the fixed-base M1 loop at rest (see `docs/loop-analysis.md`).
//!
//! Around a configuration `q*` at rest, one control period of the simulated loop (sensors,
//! measurement delay, HLS, OBSW, command delay, plant) is a linear map `x_{k+1} = A_D x_k`
//! of the loop's state; its eigenvalues say whether the loop is stable for a total loop delay
//! of `D` periods and at which frequency it oscillates when it is not.
//!
//! - [`linearize`]: the plant, the HLS map and the OBSW's PD at `q*` ([`LinearParts`]);
//! - [`zoh`]: the plant over one period with the torque held, exactly ([`zoh::discretize`]);
//! - [`loop_model`]: the closed loop of one period ([`LoopModel`]) and its spectrum;
//! - [`sweep`]: spectra over a range of delays, and the first unstable one ([`analyze`]).

pub mod linearize;
pub mod loop_model;
pub mod sweep;
pub mod zoh;

pub use linearize::{FrictionModel, LinearParts};
pub use loop_model::{LoopModel, Spectrum};
pub use sweep::{analyze, AnalysisOptions, DelayRow, LoopAnalysis, Point};
