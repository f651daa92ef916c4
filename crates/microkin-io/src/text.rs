//! Whole files as UTF-8 text, and what every message needs of it.
//!
//! Only regular files are read (a device such as `/dev/zero`, a FIFO or a folder is refused
//! before it is opened), and at most [`MAX_INPUT_BYTES`]: every input is bounded before it
//! is parsed. Text is normalised once ([`normalize`]): a leading byte-order mark is
//! dropped and a lone `\r` ends a line, as `\n` and `\r\n` do, so that every format counts
//! lines as a text editor does. [`printable`] escapes the control characters of input
//! echoed in a message, so that a message cannot drive the terminal it is shown on.

use std::borrow::Cow;
use std::io::Read;
use std::path::Path;

use crate::InputError;

/// Largest input file read (64 MiB: ten times a million-point CSV).
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Reads the whole file at `path`; `what` says what the file should contain (for messages).
///
/// # Errors
/// The file cannot be read, is not a regular file, or is larger than [`MAX_INPUT_BYTES`].
pub fn read_bytes(path: &Path, what: &str) -> Result<Vec<u8>, InputError> {
    let name = path.display().to_string();
    let cannot = |err: std::io::Error| InputError::new(&name, format!("cannot read {what}: {err}"));
    let not_regular = |meta: &std::fs::Metadata| {
        InputError::new(
            &name,
            format!(
                "is {}, not a regular file; expected a file of {what}",
                file_kind(&meta.file_type())
            ),
        )
    };
    // Checked before opening: opening a FIFO would wait for a writer.
    let meta = std::fs::metadata(path).map_err(cannot)?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    let file = std::fs::File::open(path).map_err(cannot)?;
    let meta = file.metadata().map_err(cannot)?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    let too_large = |size: String| {
        InputError::new(
            &name,
            format!(
                "the file is {size}, more than the limit of {} MiB for {what}; give a smaller file",
                MAX_INPUT_BYTES >> 20
            ),
        )
    };
    if meta.len() > MAX_INPUT_BYTES {
        return Err(too_large(format!("{} bytes", meta.len())));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_large("still growing".to_owned()));
    }
    Ok(bytes)
}

/// What a non-regular file is, for messages (`a device`, `a FIFO`, `a folder`…).
pub fn file_kind(file_type: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_char_device() || file_type.is_block_device() {
            return "a device";
        }
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    if file_type.is_dir() {
        "a folder"
    } else {
        "not a regular file"
    }
}

/// Reads the whole file at `path` as UTF-8 text.
///
/// # Errors
/// The file cannot be read or is not UTF-8 (see [`from_bytes`]).
pub fn read(path: &Path, what: &str) -> Result<String, InputError> {
    from_bytes(&path.display().to_string(), read_bytes(path, what)?, what)
}

/// `bytes` (from the file called `name`) as UTF-8 text, [`normalize`]d.
///
/// ```
/// let err = microkin_io::text::from_bytes("a.csv", b"x\ry\n\xff".to_vec(), "points").unwrap_err();
/// assert_eq!(err.to_string(), "a.csv:3: not UTF-8 text (byte 4); expected points");
/// let text = microkin_io::text::from_bytes("a.csv", b"\xef\xbb\xbfx\ry\r\n".to_vec(), "points");
/// assert_eq!(text.unwrap(), "x\ny\r\n");
/// let text = microkin_io::text::from_bytes("a.csv", b"\xef\xbb\xbfx,y\n".to_vec(), "points");
/// assert_eq!(text.unwrap(), "x,y\n");
/// ```
///
/// # Errors
/// The bytes are not UTF-8: the error names the line of the first invalid byte.
pub fn from_bytes(name: &str, bytes: Vec<u8>, what: &str) -> Result<String, InputError> {
    match String::from_utf8(bytes) {
        Ok(text) => {
            let unchanged =
                matches!(normalize(&text), Cow::Borrowed(body) if body.len() == text.len());
            Ok(if unchanged {
                text
            } else {
                normalize(&text).into_owned()
            })
        }
        Err(err) => {
            let at = err.utf8_error().valid_up_to();
            let line = line_at(&err.as_bytes()[..at]);
            Err(
                InputError::new(name, format!("not UTF-8 text (byte {at}); expected {what}"))
                    .at_line(line),
            )
        }
    }
}

/// The 1-based line of the byte after `before`: `\n`, `\r\n` and a lone `\r` each end one.
pub fn line_at(before: &[u8]) -> u64 {
    let ends = before
        .iter()
        .enumerate()
        .filter(|&(k, &b)| b == b'\n' || (b == b'\r' && before.get(k + 1) != Some(&b'\n')))
        .count();
    1 + ends as u64
}

/// `text` without a leading byte-order mark and with every lone `\r` made a `\n` (so that
/// parsers that end lines at `\n` count lines as an editor does; `\r\n` is kept). Borrowed
/// when there is nothing to change.
///
/// ```
/// use microkin_io::text::normalize;
/// assert_eq!(normalize("\u{feff}a\rb\r\nc"), "a\nb\r\nc");
/// assert!(matches!(normalize("a\r\nb"), std::borrow::Cow::Borrowed(_)));
/// ```
pub fn normalize(text: &str) -> Cow<'_, str> {
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    let bytes = body.as_bytes();
    let lone_cr = |k: usize| bytes[k] == b'\r' && bytes.get(k + 1) != Some(&b'\n');
    // A text with no `\r` at all (the common case) is found so by one fast byte search.
    if !bytes.contains(&b'\r') || !(0..bytes.len()).any(lone_cr) {
        return Cow::Borrowed(body);
    }
    let mut out = String::with_capacity(body.len());
    let mut from = 0;
    for k in (0..bytes.len()).filter(|&k| lone_cr(k)) {
        out.push_str(&body[from..k]);
        out.push('\n');
        from = k + 1;
    }
    out.push_str(&body[from..]);
    Cow::Owned(out)
}

pub use crate::escape::printable;

/// Characters people type for a minus sign that are not one: the Unicode minus `−`, the
/// figure, en and em dashes, the small and full-width hyphen-minus.
pub const LOOK_ALIKE_MINUS: [char; 6] = [
    '\u{2212}', '\u{2012}', '\u{2013}', '\u{2014}', '\u{fe63}', '\u{ff0d}',
];

/// A hint for a number that did not parse because of a look-alike character (the Unicode
/// minus `−`, en and em dashes, full-width digits' minus), or `""`.
///
/// ```
/// assert!(microkin_io::text::number_hint("\u{2212}1.5").contains("ASCII '-'"));
/// assert_eq!(microkin_io::text::number_hint("abc"), "");
/// ```
pub fn number_hint(text: &str) -> &'static str {
    if text.contains(LOOK_ALIKE_MINUS) {
        " (`−` and dashes are not minus signs: use an ASCII '-')"
    } else {
        ""
    }
}
