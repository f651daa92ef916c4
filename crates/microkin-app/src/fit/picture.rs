//! Pictures embedded in SVG figures: an image as a PNG data URI (RFC 2397, base64 of
//! RFC 4648), downscaled to a width limit.

use image::ImageEncoder;

use crate::failure::Failure;

/// `rgb`, downscaled to at most `max_width` wide, as a PNG data URI.
pub(crate) fn png_data_uri(rgb: &image::RgbImage, max_width: u32) -> Result<String, Failure> {
    let small;
    let picture = if rgb.width() > max_width {
        let height =
            (u64::from(rgb.height()) * u64::from(max_width) / u64::from(rgb.width())).max(1) as u32;
        small = image::imageops::resize(
            rgb,
            max_width,
            height,
            image::imageops::FilterType::Triangle,
        );
        &small
    } else {
        rgb
    };
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(
            picture.as_raw(),
            picture.width(),
            picture.height(),
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|err| Failure::numerical(format!("encoding the SVG's picture: {err}")))?;
    Ok(format!("data:image/png;base64,{}", base64(&bytes)))
}

/// Standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(char::from(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::base64;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (input, expected) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), expected);
        }
    }
}
