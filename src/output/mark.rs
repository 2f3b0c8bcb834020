//! A copy of the render with the traced pixels marked (`whitted render --mark`): around
//! each pixel, a small square frame, white inside black, so that it shows on any colour.
//! The pixel itself and its eight neighbours are left as rendered.

/// Inner (white) frame: pixels at this Chebyshev distance from the marked pixel.
pub const INNER: u32 = 2;
/// Outer (black) frame.
pub const OUTER: u32 = 3;

/// Draws the frames around `pixels` into 8-bit RGB bytes of a `width × height` image.
/// Frames are clipped at the image's edges, and never cover a marked pixel (of two close
/// pixels, each stays as rendered).
pub fn mark_pixels(rgb: &mut [u8], width: u32, height: u32, pixels: &[(u32, u32)]) {
    let index = |x: u32, y: u32| ((y as usize) * (width as usize) + x as usize) * 3;
    let inside: Vec<(u32, u32)> = pixels
        .iter()
        .copied()
        .filter(|&(x, y)| x < width && y < height)
        .collect();
    let kept: Vec<[u8; 3]> = inside
        .iter()
        .map(|&(x, y)| {
            let at = index(x, y);
            [rgb[at], rgb[at + 1], rgb[at + 2]]
        })
        .collect();
    for &(px, py) in &inside {
        let reach = i64::from(OUTER);
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let ring = dx.abs().max(dy.abs());
                let value = match u32::try_from(ring) {
                    Ok(INNER) => 255,
                    Ok(OUTER) => 0,
                    _ => continue,
                };
                let (x, y) = (i64::from(px) + dx, i64::from(py) + dy);
                if x < 0 || y < 0 || x >= i64::from(width) || y >= i64::from(height) {
                    continue;
                }
                let at = ((y * i64::from(width) + x) * 3) as usize;
                rgb[at..at + 3].fill(value);
            }
        }
    }
    for (&(x, y), original) in inside.iter().zip(kept) {
        let at = index(x, y);
        rgb[at..at + 3].copy_from_slice(&original);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_surround_the_pixel_and_leave_it_alone() {
        let (w, h) = (9, 9);
        let mut rgb = vec![100u8; (w * h * 3) as usize];
        mark_pixels(&mut rgb, w, h, &[(4, 4)]);
        let at = |x: u32, y: u32| rgb[((y * w + x) * 3) as usize];
        assert_eq!(at(4, 4), 100, "the pixel itself is untouched");
        assert_eq!(at(5, 5), 100, "and so are its neighbours");
        assert_eq!(at(6, 4), 255);
        assert_eq!(at(4, 2), 255);
        assert_eq!(at(7, 7), 0);
        assert_eq!(at(1, 4), 0);
        assert_eq!(at(0, 0), 100, "outside the frame");
    }

    #[test]
    fn frames_are_clipped_at_the_edges() {
        let (w, h) = (4, 3);
        let mut rgb = vec![7u8; (w * h * 3) as usize];
        mark_pixels(&mut rgb, w, h, &[(0, 0), (3, 2)]);
        assert_eq!(
            rgb[0], 7,
            "a marked pixel is not covered by the other's frame"
        );
        assert_eq!(
            rgb[(2 * 3) as usize],
            255,
            "(2, 0) is on the inner frame of (0, 0)"
        );
    }
}
