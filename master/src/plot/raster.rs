//! The PNG of a figure: its SVG rasterised by resvg (anti-aliased, sub-pixel exact) with the
//! compiled-in DejaVu faces, written as 8-bit RGB.

use std::io::BufWriter;
use std::path::Path;

use resvg::tiny_skia::{Pixmap, Transform};
use resvg::usvg::{FontdbResolver, Options, Resolvers, Tree};

/// RGB bytes, row by row, of `svg` rendered at its own size.
pub fn rasterise(svg: &str) -> Result<(u32, u32, Vec<u8>), String> {
    let fonts = FontdbResolver::new(super::font::database);
    let resolvers = Resolvers {
        font: &fonts,
        ..Resolvers::default()
    };
    let options = Options {
        font_family: "DejaVu Sans".to_owned(),
        ..Options::default()
    };
    let tree = Tree::from_str(svg, &options, &resolvers).map_err(|e| e.to_string())?;
    let size = tree.size().to_int_size();
    let mut pixmap = Pixmap::new(size.width(), size.height())
        .ok_or_else(|| format!("cannot draw {} x {} px", size.width(), size.height()))?;
    resvg::render(&tree, Transform::identity(), &mut pixmap.as_mut());
    // The figure is opaque (a white rectangle first), so premultiplied RGBA is plain RGB.
    let rgb = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    Ok((size.width(), size.height(), rgb))
}

/// Writes `svg` rendered as a PNG file.
pub fn write_png(svg: &str, path: &Path) -> Result<(), String> {
    let (width, height, rgb) = rasterise(svg)?;
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(&rgb).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
}
