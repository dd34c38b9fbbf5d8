pub use super::dopri5::Dopri5 as Dop853; // placeholder until the DOP853 file lands
