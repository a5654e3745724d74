//! The connections of a coupled system: which output feeds which input, and where signals jump.

/// One end of a connection.
#[derive(Clone, Debug, PartialEq)]
pub struct Port {
    /// Index of the simulator.
    pub instance: usize,
    /// Value reference.
    pub vr: u32,
    /// `<instance>.<variable>`.
    pub name: String,
}

/// An output feeding an input.
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    /// Source (an output).
    pub from: Port,
    /// Destination (an input).
    pub to: Port,
    /// Scale of the signal for convergence measures (None: the input's nominal value if declared,
    /// otherwise the largest magnitude seen so far).
    pub scale: Option<f64>,
}

/// A time at which some connected signals jump or kink.
#[derive(Clone, Debug, PartialEq)]
pub struct Discontinuity {
    /// When, s.
    pub time: f64,
    /// The connections whose signals jump (indices into [`crate::System::connections`]); empty: all.
    pub connections: Vec<usize>,
}
