//! Pixel buffers: row-major `f32` images, filled by the caller (the library reads no files).

use crate::FitError;

/// A single-channel image: `width × height` values, row-major (index `y·width + x`).
#[derive(Debug, Clone, PartialEq)]
pub struct GrayImage {
    width: usize,
    height: usize,
    data: Vec<f32>,
}

impl GrayImage {
    /// A black image.
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            data: vec![0.0; width * height],
        }
    }

    /// Wraps a row-major buffer.
    ///
    /// ```
    /// use geometry_fit::GrayImage;
    /// let img = GrayImage::from_vec(2, 1, vec![0.0, 1.0]).unwrap();
    /// assert_eq!(img.get(1, 0), 1.0);
    /// assert!(GrayImage::from_vec(2, 2, vec![0.0]).is_err());
    /// ```
    pub fn from_vec(width: usize, height: usize, data: Vec<f32>) -> Result<Self, FitError> {
        if data.len() != width * height {
            return Err(FitError::BufferSize {
                width,
                height,
                len: data.len(),
            });
        }
        Ok(Self {
            width,
            height,
            data,
        })
    }

    /// A buffer the library built with the right length.
    pub(super) fn from_parts(width: usize, height: usize, data: Vec<f32>) -> Self {
        debug_assert_eq!(data.len(), width * height);
        Self {
            width,
            height,
            data,
        }
    }

    /// Width (pixels).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height (pixels).
    pub fn height(&self) -> usize {
        self.height
    }

    /// The row-major values.
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// The row-major values, mutable.
    pub fn data_mut(&mut self) -> &mut [f32] {
        &mut self.data
    }

    /// The value at pixel (x, y); asserts that it is inside.
    #[track_caller]
    pub fn get(&self, x: usize, y: usize) -> f32 {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside"
        );
        self.data[y * self.width + x]
    }

    /// Bilinear interpolation at (x, y); `None` outside the pixel-centre hull.
    pub fn sample(&self, x: f64, y: f64) -> Option<f32> {
        bilinear(&self.data, self.width, self.height, x, y)
    }
}

/// Bilinear interpolation of a row-major buffer; `None` outside [0, w−1] × [0, h−1].
pub(super) fn bilinear(data: &[f32], width: usize, height: usize, x: f64, y: f64) -> Option<f32> {
    if !(x >= 0.0 && y >= 0.0 && x <= (width as f64 - 1.0) && y <= (height as f64 - 1.0)) {
        return None;
    }
    let x0 = (x.floor() as usize).min(width.saturating_sub(2));
    let y0 = (y.floor() as usize).min(height.saturating_sub(2));
    let x1 = (x0 + 1).min(width - 1);
    let y1 = (y0 + 1).min(height - 1);
    let fx = (x - x0 as f64) as f32;
    let fy = (y - y0 as f64) as f32;
    let at = |xx: usize, yy: usize| data[yy * width + xx];
    let top = at(x0, y0) * (1.0 - fx) + at(x1, y0) * fx;
    let bottom = at(x0, y1) * (1.0 - fx) + at(x1, y1) * fx;
    Some(top * (1.0 - fy) + bottom * fy)
}

/// A colour image: `width × height` RGB triples in [0, 1], row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct ColorImage {
    width: usize,
    height: usize,
    data: Vec<[f32; 3]>,
}

impl ColorImage {
    /// Wraps row-major RGB values (any range; [0, 1] is the convention).
    pub fn from_vec(width: usize, height: usize, data: Vec<[f32; 3]>) -> Result<Self, FitError> {
        if data.len() != width * height {
            return Err(FitError::BufferSize {
                width,
                height,
                len: data.len(),
            });
        }
        Ok(Self {
            width,
            height,
            data,
        })
    }

    /// From interleaved 8-bit RGB bytes (3 per pixel), scaled to [0, 1].
    ///
    /// ```
    /// use geometry_fit::ColorImage;
    /// let img = ColorImage::from_rgb8(1, 1, &[255, 0, 51]).unwrap();
    /// assert_eq!(img.data()[0], [1.0, 0.0, 0.2]);
    /// ```
    pub fn from_rgb8(width: usize, height: usize, bytes: &[u8]) -> Result<Self, FitError> {
        if bytes.len() != 3 * width * height {
            return Err(FitError::BufferSize {
                width,
                height,
                len: bytes.len() / 3,
            });
        }
        let data = bytes
            .chunks_exact(3)
            .map(|p| [0, 1, 2].map(|c| f32::from(p[c]) / 255.0))
            .collect();
        Ok(Self {
            width,
            height,
            data,
        })
    }

    /// A buffer the library built with the right length.
    pub(super) fn from_parts(width: usize, height: usize, data: Vec<[f32; 3]>) -> Self {
        debug_assert_eq!(data.len(), width * height);
        Self {
            width,
            height,
            data,
        }
    }

    /// Bilinear interpolation of the three channels at (x, y); `None` outside the
    /// pixel-centre hull.
    pub fn sample(&self, x: f64, y: f64) -> Option<[f32; 3]> {
        let (w, h) = (self.width, self.height);
        if !(x >= 0.0 && y >= 0.0 && x <= (w as f64 - 1.0) && y <= (h as f64 - 1.0)) {
            return None;
        }
        let x0 = (x.floor() as usize).min(w.saturating_sub(2));
        let y0 = (y.floor() as usize).min(h.saturating_sub(2));
        let x1 = (x0 + 1).min(w - 1);
        let y1 = (y0 + 1).min(h - 1);
        let fx = (x - x0 as f64) as f32;
        let fy = (y - y0 as f64) as f32;
        let at = |xx: usize, yy: usize| self.data[yy * w + xx];
        let (a, b, c, d) = (at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1));
        Some([0, 1, 2].map(|k| {
            let top = a[k] * (1.0 - fx) + b[k] * fx;
            let bottom = c[k] * (1.0 - fx) + d[k] * fx;
            top * (1.0 - fy) + bottom * fy
        }))
    }

    /// A grey image seen as colour (all three channels equal).
    pub fn from_gray(gray: &GrayImage) -> Self {
        Self {
            width: gray.width,
            height: gray.height,
            data: gray.data.iter().map(|&v| [v, v, v]).collect(),
        }
    }

    /// Width (pixels).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height (pixels).
    pub fn height(&self) -> usize {
        self.height
    }

    /// The row-major RGB values.
    pub fn data(&self) -> &[[f32; 3]] {
        &self.data
    }
}
