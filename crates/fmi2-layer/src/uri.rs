//! fmuResourceLocation (an RFC 3986 URI, FMI 2.0 section 2.1.5) to a local path.

use std::path::PathBuf;

/// `file:///a/b%20c`, `file:/a/b`, `file://localhost/a/b` (and a plain path) to a
/// path; other schemes and remote hosts give `None`.
pub fn resource_path(location: &str) -> Option<PathBuf> {
    let location = location.trim();
    if location.is_empty() {
        return None;
    }
    let rest = match location.get(..5) {
        Some(s) if s.eq_ignore_ascii_case("file:") => &location[5..],
        _ => {
            // No scheme: a path as it is (some importers pass one).
            return if location.contains("://") { None } else { Some(PathBuf::from(location)) };
        }
    };
    let path = if let Some(after) = rest.strip_prefix("//") {
        // authority, then the path
        let (host, path) = match after.find('/') {
            Some(i) => (&after[..i], &after[i..]),
            None => (after, ""),
        };
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        path
    } else {
        rest
    };
    let decoded = percent_decode(path)?;
    if decoded.is_empty() {
        return None;
    }
    Some(PathBuf::from(decoded))
}

fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_of_every_common_form_become_paths() {
        assert_eq!(resource_path("file:///tmp/x%20y/resources"), Some(PathBuf::from("/tmp/x y/resources")));
        assert_eq!(resource_path("file:/tmp/r"), Some(PathBuf::from("/tmp/r")));
        assert_eq!(resource_path("file://localhost/tmp/r/"), Some(PathBuf::from("/tmp/r/")));
        assert_eq!(resource_path("FILE:///tmp/r"), Some(PathBuf::from("/tmp/r")));
        assert_eq!(resource_path("/plain/path"), Some(PathBuf::from("/plain/path")));
        assert_eq!(resource_path("file://server/share"), None);
        assert_eq!(resource_path("http://example.com/r"), None);
        assert_eq!(resource_path(""), None);
        assert_eq!(resource_path("file:///bad%zz"), None);
    }
}
