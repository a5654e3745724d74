//! The resource location handed to fmi2Instantiate: a `file:` URI of the FMU's resources folder.

use std::path::PathBuf;

/// The folder of a `file:///path`, `file:/path` or `file://localhost/path` URI (percent-decoded).
pub fn resource_folder(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file://localhost/")
        .map(|r| format!("/{r}"))
        .or_else(|| uri.strip_prefix("file:///").map(|r| format!("/{r}")))
        .or_else(|| uri.strip_prefix("file:/").filter(|r| !r.starts_with('/')).map(|r| format!("/{r}")))
        .ok_or_else(|| format!("the resource location `{uri}` is not a file:/ URI"))?;
    Ok(PathBuf::from(percent_decode(&rest)?))
}

fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s.get(i + 1..i + 3).ok_or_else(|| format!("bad escape in `{s}`"))?;
            out.push(u8::from_str_radix(hex, 16).map_err(|_| format!("bad escape %{hex} in `{s}`"))?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("`{s}` is not UTF-8 once decoded"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_the_uri_forms_of_the_standard() {
        for uri in ["file:///tmp/a%20b/resources", "file:/tmp/a%20b/resources", "file://localhost/tmp/a%20b/resources"]
        {
            assert_eq!(resource_folder(uri).unwrap(), PathBuf::from("/tmp/a b/resources"), "{uri}");
        }
    }

    #[test]
    fn refuses_other_schemes() {
        assert!(resource_folder("http://x/resources").is_err());
        assert!(resource_folder("/tmp/resources").is_err());
        assert!(resource_folder("file:///tmp/%zz").is_err());
    }
}
