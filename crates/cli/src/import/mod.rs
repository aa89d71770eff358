//! Importers: C3D and OpenSim TRC + MOT recordings → [`Recording`] → MCAP.

pub mod axes;
mod c3d;
pub mod c3d_params;
mod plates;
mod recording;
mod trc;

pub use c3d::{parse_c3d, read_c3d, unit_scale};
pub use plates::UNLOADED_N;
pub use recording::{Recording, SubjectInfo, TABLE_SCHEMA, Table};
pub use trc::{parse_mot, parse_trc, read_trc};
