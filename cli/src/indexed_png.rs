//! Palette (indexed, 8-bit) PNG encoding of a rendered RGB image.
//!
//! The plots are a few flat colours plus the anti-aliased edges of text and lines. An image of
//! at most 256 colours gets an exact palette. A larger one keeps its 256 most frequent colours
//! exactly (the flat colours: background, series, grid, band) and maps each other pixel, an
//! anti-aliasing shade, to the nearest of them: the flat colours stay exact, which a general
//! quantiser does not promise. The image is then compressed at the `png` crate's best level,
//! unfiltered (filters rarely help an indexed image).

use std::collections::HashMap;

/// An indexed image: the palette (RGB) and one palette index per pixel.
pub struct Indexed {
    pub palette: Vec<[u8; 3]>,
    pub pixels: Vec<u8>,
}

/// The colour of each pixel of `rgb` (3 bytes a pixel) as a palette of at most 256 colours.
pub fn quantise(rgb: &[u8]) -> Indexed {
    let mut counts: HashMap<[u8; 3], u32> = HashMap::new();
    for p in rgb.chunks_exact(3) {
        *counts.entry([p[0], p[1], p[2]]).or_insert(0) += 1;
    }
    let mut colours: Vec<([u8; 3], u32)> = counts.into_iter().collect();
    // Most frequent first; ties by colour, so that the output does not depend on hashing.
    colours.sort_unstable_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    colours.truncate(256);
    let palette: Vec<[u8; 3]> = colours.iter().map(|c| c.0).collect();
    let mut index: HashMap<[u8; 3], u8> = palette
        .iter()
        .enumerate()
        .map(|(i, &c)| (c, i as u8))
        .collect();
    let pixels = rgb
        .chunks_exact(3)
        .map(|p| {
            let c = [p[0], p[1], p[2]];
            *index.entry(c).or_insert_with(|| nearest(&palette, c))
        })
        .collect();
    Indexed { palette, pixels }
}

/// The index of the palette colour nearest to `c` (squared RGB distance, weighted roughly as
/// the eye weights the channels).
fn nearest(palette: &[[u8; 3]], c: [u8; 3]) -> u8 {
    let distance = |p: &[u8; 3]| {
        let d = |k: usize| i32::from(p[k]) - i32::from(c[k]);
        2 * d(0) * d(0) + 4 * d(1) * d(1) + 3 * d(2) * d(2)
    };
    (0..palette.len())
        .min_by_key(|&i| distance(&palette[i]))
        .unwrap_or(0) as u8
}

/// The PNG file of the `width` x `height` image `rgb` (3 bytes a pixel, rows top to bottom).
pub fn encode(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, png::EncodingError> {
    let image = quantise(rgb);
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Indexed);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_palette(image.palette.concat());
    encoder.set_compression(png::Compression::Best);
    encoder.set_filter(png::FilterType::NoFilter);
    encoder.set_adaptive_filter(png::AdaptiveFilterType::NonAdaptive);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&image.pixels)?;
    writer.finish()?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(bytes: &[u8]) -> (png::OutputInfo, Vec<u8>, Vec<u8>) {
        let decoder = png::Decoder::new(bytes);
        let mut reader = decoder.read_info().unwrap();
        let palette = reader.info().palette.as_ref().unwrap().to_vec();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        (info, palette, buf)
    }

    #[test]
    fn few_colours_are_kept_exactly() {
        let (w, h) = (40u32, 30u32);
        let rgb: Vec<u8> = (0..w * h)
            .flat_map(|i| match i % 7 {
                0 => [31, 119, 180],
                1 | 2 => [255, 255, 255],
                3 => [214, 39, 40],
                _ => [(i % 200) as u8, 10, 20],
            })
            .collect();
        let bytes = encode(&rgb, w, h).unwrap();
        let (info, palette, pixels) = decode(&bytes);
        assert_eq!((info.width, info.height), (w, h));
        assert_eq!(info.color_type, png::ColorType::Indexed);
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        let back: Vec<u8> = pixels
            .iter()
            .flat_map(|&i| palette[3 * i as usize..3 * i as usize + 3].to_vec())
            .collect();
        assert_eq!(back, rgb);
    }

    #[test]
    fn many_colours_keep_the_frequent_ones_and_map_the_rest_to_the_nearest() {
        // A white image with a blue line, and 2000 rare shades (as anti-aliasing makes).
        let (w, h) = (200u32, 100u32);
        let mut rgb = vec![255u8; (w * h * 3) as usize];
        for x in 0..w as usize {
            rgb[3 * (50 * w as usize + x)..][..3].copy_from_slice(&[31, 119, 180]);
        }
        for k in 0..2000usize {
            let shade = [(k % 256) as u8, (k / 8 % 256) as u8, 128];
            rgb[3 * k..][..3].copy_from_slice(&shade);
        }
        let image = quantise(&rgb);
        assert_eq!(image.palette.len(), 256);
        let colour = |i: usize| image.palette[image.pixels[i] as usize];
        assert_eq!(colour(50 * w as usize + 7), [31, 119, 180]);
        assert_eq!(colour(w as usize * h as usize - 1), [255, 255, 255]);
        for k in 0..2000usize {
            let p = [rgb[3 * k], rgb[3 * k + 1], rgb[3 * k + 2]];
            let best = nearest(&image.palette, p);
            assert_eq!(colour(k), image.palette[best as usize], "{p:?}");
            if image.palette.contains(&p) {
                assert_eq!(colour(k), p);
            }
        }
    }
}
