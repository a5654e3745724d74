//! The GUID ties a modelDescription.xml to the configuration the binary is instantiated with.

use sha2::{Digest, Sha256};

/// A GUID `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the model identifier, the crate version and the
/// configuration text: the same configuration gives the same GUID, any change a different one.
pub fn guid(identifier: &str, config: &str) -> String {
    let mut hash = Sha256::new();
    hash.update(identifier.as_bytes());
    hash.update([0]);
    hash.update(env!("CARGO_PKG_VERSION").as_bytes());
    hash.update([0]);
    hash.update(config.as_bytes());
    let d = hash.finalize();
    let hex: String = d[..16].iter().map(|b| format!("{b:02x}")).collect();
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}
