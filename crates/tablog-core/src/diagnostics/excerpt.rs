//! The part of a source file a diagnostic shows: the lines around its spans, with very long
//! lines cut to a window around the span.
//!
//! Input: a file's text and the byte spans to show. Output: an [`Excerpt`] (a miette source
//! that reports the file's own line and column numbers) and the spans moved into it. Rendering
//! from an excerpt keeps a diagnostic's size independent of the file's (a parse error in a
//! 20 MB one-line file prints a few hundred bytes) and keeps every column the renderer pads to
//! small.

use miette::{MietteError, MietteSpanContents, SourceCode, SourceSpan, SpanContents};

/// Longest line shown whole, in bytes; a longer one is cut around its spans.
const MAX_LINE_BYTES: usize = 240;
/// Bytes kept on each side of a span on a cut line.
const CUT_MARGIN: usize = 60;
/// Lines shown above and below the spans (miette shows one of them as context).
const WINDOW_LINES: usize = 2;
/// Lines of a span that are underlined; the rest of a longer span is left out.
const MAX_SPAN_LINES: usize = 4;
/// The mark that stands for the text cut from a line.
const ELLIPSIS: &str = "…";

/// A window of a source file, shown with the file's line and column numbers.
pub(super) struct Excerpt {
    name: String,
    text: String,
    /// The file's line number (from 0) of the excerpt's first line.
    first_line: usize,
    /// For each line of the excerpt: how many columns (bytes) its text is left of the file's.
    column_shift: Vec<usize>,
}

impl SourceCode for Excerpt {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let inner = self
            .text
            .read_span(span, context_lines_before, context_lines_after)?;
        let shift = self.column_shift.get(inner.line()).copied().unwrap_or(0);
        Ok(Box::new(MietteSpanContents::new_named(
            self.name.clone(),
            inner.data(),
            *inner.span(),
            inner.line() + self.first_line,
            inner.column() + shift,
            inner.line_count(),
        )))
    }
}

/// One line of the excerpt and where it came from.
struct ShownLine {
    /// Byte range of the line in the file (without its newline).
    file_start: usize,
    file_end: usize,
    /// Where the line starts in the excerpt.
    excerpt_start: usize,
    /// The kept part of the line, as offsets from `file_start`.
    kept_from: usize,
    kept_to: usize,
    /// Bytes of the cut mark put before the kept part (0 if nothing was cut there).
    mark: usize,
}

impl ShownLine {
    fn translate(&self, offset: usize) -> usize {
        let col = offset.saturating_sub(self.file_start);
        let kept = col.clamp(self.kept_from, self.kept_to) - self.kept_from;
        self.excerpt_start + self.mark + kept
    }
}

/// Builds the excerpt of `text` that shows `spans` (byte offset, length); returns it with the
/// spans moved into it.
pub(super) fn excerpt(
    name: &str,
    text: &str,
    spans: &[(usize, usize)],
) -> (Excerpt, Vec<(usize, usize)>) {
    let clipped: Vec<(usize, usize)> = spans
        .iter()
        .map(|&(start, len)| clip_span(text, start.min(text.len()), len))
        .collect();
    let line_of = |offset: usize| {
        text.as_bytes()[..offset]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
    };
    let first = clipped.iter().map(|&(s, _)| line_of(s)).min().unwrap_or(0);
    let first_line = first.saturating_sub(WINDOW_LINES);
    let last = clipped
        .iter()
        .map(|&(s, e)| line_of(e.max(s)))
        .max()
        .unwrap_or(0)
        + WINDOW_LINES;

    // The file offset where `first_line` starts.
    let mut start = 0;
    for _ in 0..first_line {
        start = text[start..]
            .find('\n')
            .map_or(text.len(), |p| start + p + 1);
    }
    let mut out = String::new();
    let mut lines = Vec::new();
    let mut column_shift = Vec::new();
    let mut line_start = start;
    for _ in first_line..=last {
        let line_end = text[line_start..]
            .find('\n')
            .map_or(text.len(), |p| line_start + p);
        let len = line_end - line_start;
        let (kept_from, kept_to) = if len <= MAX_LINE_BYTES {
            (0, len)
        } else {
            kept_window(text, line_start, line_end, &clipped)
        };
        let mark = if kept_from > 0 { ELLIPSIS.len() } else { 0 };
        let excerpt_start = out.len();
        if mark > 0 {
            out.push_str(ELLIPSIS);
        }
        out.push_str(&text[line_start + kept_from..line_start + kept_to]);
        if kept_to < len {
            out.push_str(ELLIPSIS);
        }
        // miette counts columns in bytes.
        column_shift.push(kept_from - mark);
        lines.push(ShownLine {
            file_start: line_start,
            file_end: line_end,
            excerpt_start,
            kept_from,
            kept_to,
            mark,
        });
        if line_end >= text.len() {
            break;
        }
        out.push('\n');
        line_start = line_end + 1;
    }
    let translate = |offset: usize| {
        lines
            .iter()
            .find(|l| offset <= l.file_end)
            .or(lines.last())
            .map_or(0, |l| l.translate(offset))
    };
    let moved = clipped
        .iter()
        .map(|&(s, e)| {
            let a = translate(s);
            (a, translate(e).max(a) - a)
        })
        .collect();
    let excerpt = Excerpt {
        name: name.to_string(),
        text: out,
        first_line,
        column_shift,
    };
    (excerpt, moved)
}

/// A span as (start, end), shortened to its first [`MAX_SPAN_LINES`] lines.
fn clip_span(text: &str, start: usize, len: usize) -> (usize, usize) {
    let end = (start + len).min(text.len());
    let mut cut = start;
    for _ in 0..MAX_SPAN_LINES {
        match text[cut..end].find('\n') {
            Some(p) => cut += p + 1,
            None => return (start, end),
        }
    }
    (start, cut.saturating_sub(1).max(start))
}

/// The part of a long line to keep: the spans on it with a margin, at most a few hundred bytes,
/// on character boundaries.
fn kept_window(
    text: &str,
    line_start: usize,
    line_end: usize,
    spans: &[(usize, usize)],
) -> (usize, usize) {
    let len = line_end - line_start;
    let on_line: Vec<(usize, usize)> = spans
        .iter()
        .filter(|&&(s, e)| s <= line_end && e >= line_start)
        .map(|&(s, e)| (s.max(line_start) - line_start, e.min(line_end) - line_start))
        .collect();
    let lo = on_line.iter().map(|&(s, _)| s).min().unwrap_or(0);
    let hi = on_line
        .iter()
        .map(|&(_, e)| e)
        .max()
        .unwrap_or(0)
        .max(lo + 1);
    let from = lo.saturating_sub(CUT_MARGIN);
    let to = (hi + CUT_MARGIN).min(from + MAX_LINE_BYTES).min(len);
    let line = &text[line_start..line_end];
    let mut from = from;
    while !line.is_char_boundary(from) {
        from -= 1;
    }
    let mut to = to;
    while !line.is_char_boundary(to) {
        to += 1;
    }
    (from, to)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_files_are_kept_with_their_line_numbers() {
        let text = "a.\nb.\nc :- d.\ne.\nf.\ng.\n";
        let at = text.find("d.").unwrap();
        let (ex, spans) = excerpt("x.pl", text, &[(at, 1)]);
        assert_eq!(ex.first_line, 0);
        assert_eq!(&ex.text[spans[0].0..spans[0].0 + 1], "d");
        assert!(
            ex.text.contains("f.") && !ex.text.contains("g."),
            "{}",
            ex.text
        );
    }

    #[test]
    fn a_long_line_is_cut_around_the_span() {
        let text = format!("{}query(a). )\n", " ".repeat(70_000));
        let at = text.rfind(')').unwrap();
        let (ex, spans) = excerpt("x.pl", &text, &[(at, 1)]);
        assert!(ex.text.len() < 400, "{}", ex.text.len());
        assert!(ex.text.starts_with(ELLIPSIS));
        assert_eq!(&ex.text[spans[0].0..spans[0].0 + 1], ")");
        let read = ex.read_span(&(spans[0].0, 1).into(), 0, 0).unwrap();
        assert_eq!(read.column(), at);
    }

    #[test]
    fn a_span_over_many_lines_is_shortened() {
        let text = "p :-\n a,\n b,\n c,\n d,\n e,\n f.\n";
        let (ex, spans) = excerpt("x.pl", text, &[(0, text.len() - 1)]);
        assert!(!ex.text.contains(" f."), "{}", ex.text);
        assert!(spans[0].1 > 0);
    }
}
