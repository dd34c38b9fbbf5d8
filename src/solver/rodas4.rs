pub use super::dopri5::Dopri5 as Rodas4; // placeholder until the RODAS4 file lands
