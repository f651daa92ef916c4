//! Reading inputs, in one place for every command: files (each one read is remembered in
//! the run's [`Files`], so that no output can replace an input), and through the file formats of [`microkin_io`]:
//! RON configurations (errors at the field's own line and column) and CSV tables matched
//! by header name (errors at the file line and column name). Images are decoded here.
//! Every failure is a [`Failure::Input`].

use std::fmt;
use std::ops::Deref;
use std::path::Path;

use microkin_io::parse_finite;
use serde::de::DeserializeOwned;

use crate::failure::Failure;
use crate::files::Files;

/// Reads a whole file as an input of the run `files`; `what` says what the file should
/// contain.
pub fn read_bytes(files: &Files, path: &Path, what: &str) -> Result<Vec<u8>, Failure> {
    let bytes = microkin_io::text::read_bytes(path, what)?;
    files.record_input(path);
    Ok(bytes)
}

/// Reads a whole file as UTF-8 text, an input of the run `files`; `what` says what the
/// file should contain.
pub fn read_text(files: &Files, path: &Path, what: &str) -> Result<String, Failure> {
    text_from_bytes(
        &path.display().to_string(),
        read_bytes(files, path, what)?,
        what,
    )
}

/// `bytes` (from the file called `name`) as UTF-8 text.
pub fn text_from_bytes(name: &str, bytes: Vec<u8>, what: &str) -> Result<String, Failure> {
    Ok(microkin_io::text::from_bytes(name, bytes, what)?)
}

/// An input error of a library that names the field it is about, as a path into the file
/// (`tubes[1].inner_diameter`); see [`located`].
pub trait FieldError: fmt::Display {
    /// The field path, or `None` when the error is not about one field.
    fn field_path(&self) -> Option<String>;
}

/// [`FieldError`] for library errors with an inherent `field_path` (the same method).
macro_rules! field_errors {
    ($($error:ty),* $(,)?) => {
        $(impl FieldError for $error {
            fn field_path(&self) -> Option<String> {
                <$error>::field_path(self)
            }
        })*
    };
}

field_errors!(
    ctr_mechanics::MechanicsError,
    ctr_mechanics::ObjProblem,
    ctr_mechanics::design::TaskError,
    ctr_kinematics::KinematicsError,
    hexapod_model::ModelError,
    hexapod_calib::CalibError,
    ctr_calib::CalibError,
    geometry_fit::FitError,
    microkin_io::InputError,
);

/// `name:LINE:COLUMN: message`, at the field `err` names in the RON `text`, or
/// `name: message` when it names none.
pub fn located(name: &str, text: &str, err: &impl FieldError) -> String {
    microkin_io::ron::at_field(name, text, err.field_path().as_deref(), err).to_string()
}

/// Parses RON `text` (from the file or fixture called `name`) into `T`. A syntax or type
/// error names the line, the column and the innermost field there.
pub fn ron_str<T: DeserializeOwned>(name: &str, text: &str, what: &str) -> Result<T, Failure> {
    Ok(microkin_io::ron::parse(name, text, what)?)
}

/// Parses RON `text` into its file form `F`, then checks it into `T` with `check`, whose
/// error is located at the field it names.
pub fn ron_checked<F, T, E>(
    name: &str,
    text: &str,
    what: &str,
    check: impl FnOnce(F) -> Result<T, E>,
) -> Result<T, Failure>
where
    F: DeserializeOwned,
    E: FieldError,
{
    let file: F = ron_str(name, text, what)?;
    check(file).map_err(|err| Failure::input(located(name, text, &err)))
}

/// A CSV table read by a command: [`microkin_io::CsvTable`], with its file remembered as
/// an input of the run.
#[derive(Debug, Clone)]
pub struct CsvTable(microkin_io::CsvTable);

impl CsvTable {
    /// Reads the CSV file at `path`; `what` names the expected content for messages.
    pub fn read(files: &Files, path: &Path, what: &str) -> Result<Self, Failure> {
        let text = read_text(files, path, what)?;
        Ok(Self(microkin_io::CsvTable::from_text(
            path.display().to_string(),
            text,
            what,
        )?))
    }

    /// Parses CSV `text` from the file or fixture called `name`.
    pub fn parse(name: &str, text: &str, what: &str) -> Result<Self, Failure> {
        Ok(Self(microkin_io::CsvTable::parse(name, text, what)?))
    }
}

impl Deref for CsvTable {
    type Target = microkin_io::CsvTable;

    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

/// Reads and decodes the image at `path` as 8-bit RGB (PNG, JPEG or BMP).
pub fn image(files: &Files, path: &Path) -> Result<image::RgbImage, Failure> {
    let bytes = read_bytes(files, path, "an image")?;
    image_from_bytes(&path.display().to_string(), &bytes)
}

/// Most working memory an image may need to be measured (bytes): with the decoder's and
/// the process's own, well inside a 4 GiB address space.
const IMAGE_MEMORY: u64 = 2_000_000_000;

/// Decodes image `bytes` from the file called `name` as 8-bit RGB; at least 8×8 pixels,
/// and no more than measuring it in `IMAGE_MEMORY` allows (from the header's
/// dimensions, before anything is decoded).
pub fn image_from_bytes(name: &str, bytes: &[u8]) -> Result<image::RgbImage, Failure> {
    let open = || {
        let reader = image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|err| Failure::input(format!("{name}: cannot read the image: {err}")))?;
        if reader.format().is_none() {
            return Err(Failure::input(format!(
                "{name}: not a PNG, JPEG or BMP image (unrecognised content)"
            )));
        }
        Ok(reader)
    };
    let (width, height) = open()?.into_dimensions().map_err(|err| {
        Failure::input(format!(
            "{name}: cannot decode the image ({err}); expected PNG, JPEG or BMP"
        ))
    })?;
    let (w, h) = (u64::from(width), u64::from(height));
    let needed = geometry_fit::tube_working_memory(w, h);
    if needed > IMAGE_MEMORY {
        let most = IMAGE_MEMORY / geometry_fit::BYTES_PER_PIXEL;
        return Err(Failure::input(format!(
            "{name}: the image is {width}×{height} pixels ({:.1} Mpx); measuring it would \
             need about {:.1} GB of memory, more than the {:.1} GB allowed ({:.1} Mpx, e.g. \
             {side}×{side}); downscale or crop the image",
            (w * h) as f64 / 1e6,
            needed as f64 / 1e9,
            IMAGE_MEMORY as f64 / 1e9,
            most as f64 / 1e6,
            side = (most as f64).sqrt().floor()
        )));
    }
    let mut reader = open()?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(width);
    limits.max_image_height = Some(height);
    limits.max_alloc = Some(IMAGE_MEMORY);
    reader.limits(limits);
    let decoded = reader.decode().map_err(|err| {
        Failure::input(format!(
            "{name}: cannot decode the image ({err}); expected PNG, JPEG or BMP"
        ))
    })?;
    let rgb = decoded.to_rgb8();
    if rgb.width() < 8 || rgb.height() < 8 {
        return Err(Failure::input(format!(
            "{name}: the image is {}×{} pixels; at least 8×8 is needed",
            rgb.width(),
            rgb.height()
        )));
    }
    Ok(rgb)
}

/// Parses a comma-separated list of exactly `N` finite numbers given for option `option`,
/// such as `--from 120,300`, into an array ([`number_list`]).
pub fn numbers<const N: usize>(option: &str, text: &str) -> Result<[f64; N], Failure> {
    let v = number_list(option, text, N)?;
    Ok(std::array::from_fn(|i| v[i]))
}

/// Parses a comma-separated list of exactly `n` finite numbers given for option `option`,
/// such as `--pose 1,2,3,0,0,0`.
pub fn number_list(option: &str, text: &str, n: usize) -> Result<Vec<f64>, Failure> {
    let values = text
        .split(',')
        .map(|item| {
            parse_finite(item.trim()).ok_or_else(|| {
                Failure::input(format!(
                    "{option}: expected a finite number, got `{}`{}",
                    item.trim(),
                    microkin_io::text::number_hint(item)
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    if values.len() != n {
        return Err(Failure::input(format!(
            "{option}: expected {n} comma-separated numbers, got {}",
            values.len()
        )));
    }
    Ok(values)
}
