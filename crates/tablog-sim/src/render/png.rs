//! A strip as a PNG image: the SVG document rasterised by resvg, its labels set in a sans-serif
//! face of the system's fonts.

use resvg::{tiny_skia, usvg};

/// Faces tried, in order, for the pictures' `sans-serif` labels.
const SANS_FACES: [&str; 5] = [
    "DejaVu Sans",
    "Liberation Sans",
    "Noto Sans",
    "FreeSans",
    "Arial",
];

/// The PNG bytes of an SVG document drawn at `zoom` times its size, and a note when the
/// system has no fonts (the picture is then drawn without its labels).
pub fn png(svg: &str, zoom: f32) -> Result<(Vec<u8>, Option<String>), String> {
    let mut options = usvg::Options::default();
    let fonts = options.fontdb_mut();
    fonts.load_system_fonts();
    let note = if fonts.is_empty() {
        Some(
            "no system fonts were found, so the PNG has no labels (install e.g. fonts-dejavu-core)"
                .to_string(),
        )
    } else {
        let known: Vec<String> = fonts
            .faces()
            .flat_map(|f| f.families.iter().map(|(name, _)| name.clone()))
            .collect();
        let sans = SANS_FACES
            .iter()
            .find(|name| known.iter().any(|k| k == *name))
            .map(|name| name.to_string())
            .or_else(|| known.first().cloned());
        if let Some(sans) = sans {
            fonts.set_sans_serif_family(sans);
        }
        None
    };
    let tree = usvg::Tree::from_str(svg, &options)
        .map_err(|e| format!("the picture does not parse as SVG: {e}"))?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(zoom)
        .ok_or("the picture is empty")?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| format!("a {}×{} image is too large", size.width(), size.height()))?;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(zoom, zoom),
        &mut pixmap.as_mut(),
    );
    let bytes = pixmap
        .encode_png()
        .map_err(|e| format!("cannot encode the PNG: {e}"))?;
    Ok((bytes, note))
}
