//! The Bridge FMU's model ([`BridgeFmu`]): the FMI variable table, parameters, outputs and state of
//! the structural models of `vbi-structure` (the simply supported beam, the tied arches by modal
//! superposition or by HHT-α), configured from a scenario. The exported FMU is `vbi-bridge-fmu`.

mod fmu;

pub use fmu::BridgeFmu;
