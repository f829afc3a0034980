//! The FMU's resources folder from the `fmuResourceLocation` URI a master
//! passes to fmi2Instantiate (FMI 2.0 section 2.1.5: a URI, in practice
//! `file:///abs/path/resources` with or without a trailing slash, and with
//! percent-encoded characters from FMPy's `Path.as_uri()`).

use std::path::PathBuf;

/// The local directory of a `file:` URI: `file:///p`, `file://localhost/p`
/// and `file:/p` are accepted, `%XX` escapes decoded. `None` for another
/// scheme, a remote host, a malformed escape or a path that is not
/// absolute.
pub fn resource_dir(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // authority: empty or localhost
        let slash = after.find('/')?;
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return None;
    }
    let decoded = percent_decode(path)?;
    // file:///C:/dir on Windows: drop the slash before the drive letter
    #[cfg(windows)]
    let decoded = {
        let b = decoded.as_bytes();
        if b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
            decoded[1..].to_string()
        } else {
            decoded
        }
    };
    Some(PathBuf::from(decoded))
}

/// `%XX` escapes decoded; `None` for a truncated or non-hex escape or a
/// result that is not UTF-8.
fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn file_uris_give_their_directory() {
        assert_eq!(resource_dir("file:///tmp/x/resources/"), Some(PathBuf::from("/tmp/x/resources/")));
        assert_eq!(resource_dir("file:///tmp/x/resources"), Some(PathBuf::from("/tmp/x/resources")));
        assert_eq!(resource_dir("file://localhost/tmp/a%20b"), Some(PathBuf::from("/tmp/a b")));
        assert_eq!(resource_dir("file:/tmp/r"), Some(PathBuf::from("/tmp/r")));
        for bad in
            ["", "/tmp/r", "http://h/r", "file://host/r", "file:relative", "file:///a%2", "file:///a%zz", "file:///%ff"]
        {
            assert_eq!(resource_dir(bad), None, "{bad}");
        }
    }
}
