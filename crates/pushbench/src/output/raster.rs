//! Rectangles and copies on RGB frames. One convention for every picture: a rectangle is its
//! top-left corner (`x`, `y`) and its size (`w`, `h`), px; whatever falls outside the image
//! is clipped.

use pushbench_sim::render::Rgb8Image;

/// Fills a `w`×`h` px rectangle at (`x`, `y`) px with `rgb`, clipped to the image.
pub fn fill_rect(img: &mut Rgb8Image, x: usize, y: usize, w: usize, h: usize, rgb: [u8; 3]) {
    let (x1, y1) = ((x + w).min(img.width), (y + h).min(img.height));
    for yy in y.min(y1)..y1 {
        let row = yy * img.width;
        for xx in x.min(x1)..x1 {
            img.data[(row + xx) * 3..][..3].copy_from_slice(&rgb);
        }
    }
}

/// Copies `src` into `dst` with its top-left corner at (`x`, `y`) px, clipped (a malformed
/// `src` whose buffer does not match its size is skipped).
pub fn blit(dst: &mut Rgb8Image, src: &Rgb8Image, x: usize, y: usize) {
    if src.data.len() != src.width * src.height * 3 {
        return;
    }
    for row in 0..src.height {
        let dy = y + row;
        if dy >= dst.height || x >= dst.width {
            break;
        }
        let n = src.width.min(dst.width - x);
        let d = (dy * dst.width + x) * 3;
        let s = row * src.width * 3;
        dst.data[d..d + n * 3].copy_from_slice(&src.data[s..s + n * 3]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fills_and_copies_clipped() {
        let mut img = Rgb8Image::filled(4, 3, [0, 0, 0]);
        fill_rect(&mut img, 3, 2, 5, 5, [9, 9, 9]); // only the corner pixel is inside
        let lit: Vec<usize> = (0..12).filter(|&i| img.data[i * 3] == 9).collect();
        assert_eq!(lit, vec![11]);
        let src = Rgb8Image::filled(2, 2, [7, 7, 7]);
        blit(&mut img, &src, 3, 0); // one column inside
        let lit: Vec<usize> = (0..12).filter(|&i| img.data[i * 3] == 7).collect();
        assert_eq!(lit, vec![3, 7]);
        blit(&mut img, &src, 9, 9); // entirely outside: nothing, no panic
    }
}
