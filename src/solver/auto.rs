pub use super::dopri5::Dopri5 as Auto; // placeholder until the auto file lands
