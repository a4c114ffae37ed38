//! Diagnostics shared by every stage: errors are data (class, stable code, spans, help), rendered
//! in one place with miette.
//!
//! Input: [`Diagnostic`] values collected by the stages. Output: text for a terminal (with or
//! without colour) whose first line starts with ProbLog's error class name, so scripts can tell
//! errors apart (`ParseError`, `UnknownClause`, ...).

mod excerpt;

use crate::source::{SourceMap, Span};
use std::fmt;

/// ProbLog's error classes, printed as the first word of every message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorClass {
    ParseError,
    UnknownClause,
    NonGroundProbabilisticClause,
    NegativeCycle,
    InconsistentEvidenceError,
    NonGroundQuery,
    InvalidValue,
    CallModeError,
    IndirectCallCycleError,
    GroundingError,
    UnmatchedCharacter,
    ArithmeticError,
    TypeError,
    GroundingLimit,
    CompilationLimit,
    UnsupportedFeature,
    UserError,
    IoError,
    OccursCheck,
}

impl ErrorClass {
    pub fn name(self) -> &'static str {
        match self {
            ErrorClass::ParseError => "ParseError",
            ErrorClass::UnknownClause => "UnknownClause",
            ErrorClass::NonGroundProbabilisticClause => "NonGroundProbabilisticClause",
            ErrorClass::NegativeCycle => "NegativeCycle",
            ErrorClass::InconsistentEvidenceError => "InconsistentEvidenceError",
            ErrorClass::NonGroundQuery => "NonGroundQuery",
            ErrorClass::InvalidValue => "InvalidValue",
            ErrorClass::CallModeError => "CallModeError",
            ErrorClass::IndirectCallCycleError => "IndirectCallCycleError",
            ErrorClass::GroundingError => "GroundingError",
            ErrorClass::UnmatchedCharacter => "UnmatchedCharacter",
            ErrorClass::ArithmeticError => "ArithmeticError",
            ErrorClass::TypeError => "TypeError",
            ErrorClass::GroundingLimit => "GroundingLimit",
            ErrorClass::CompilationLimit => "CompilationLimit",
            ErrorClass::UnsupportedFeature => "UnsupportedFeature",
            ErrorClass::UserError => "UserError",
            ErrorClass::IoError => "IOError",
            ErrorClass::OccursCheck => "OccursCheck",
        }
    }
}

/// One error with everything needed to render it; no prose is built until rendering.
#[derive(Clone, Debug)]
pub struct Diagnostic {
    pub class: ErrorClass,
    /// Stable machine-readable code, e.g. `tablog::parse::unexpected_token`.
    pub code: &'static str,
    pub message: String,
    /// The main location and its label.
    pub span: Option<Span>,
    pub label: String,
    /// Further locations (other atoms of a cycle, the other AD head, ...).
    pub related: Vec<(Span, String)>,
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic; a message longer than [`MAX_MESSAGE_CHARS`] (one that quotes a huge
    /// term or atom) keeps its start and end around a note of how much was left out.
    pub fn new(class: ErrorClass, code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            class,
            code,
            message: shortened(message.into()),
            span: None,
            label: String::new(),
            related: Vec::new(),
            help: None,
        }
    }

    pub fn at(mut self, span: Span, label: impl Into<String>) -> Diagnostic {
        self.span = Some(span);
        self.label = label.into();
        self
    }

    pub fn also(mut self, span: Span, label: impl Into<String>) -> Diagnostic {
        self.related.push((span, label.into()));
        self
    }

    pub fn help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// The one-line form: `Class: message`.
    pub fn headline(&self) -> String {
        format!("{}: {}", self.class.name(), self.message)
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.headline())
    }
}

/// Adapter that lets miette's graphical handler draw one [`Diagnostic`] over an excerpt of
/// its source file (spans already moved into the excerpt).
struct MietteView<'a> {
    diag: &'a Diagnostic,
    /// Show the stable code (`tablog::parse::syntax`) above the message.
    code: bool,
    source: Option<excerpt::Excerpt>,
    /// The main span and the related ones shown with it, in excerpt offsets.
    labels: Vec<(usize, usize, String)>,
}

impl fmt::Debug for MietteView<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.diag.headline())
    }
}

impl fmt::Display for MietteView<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.diag.headline())
    }
}

impl std::error::Error for MietteView<'_> {}

impl miette::Diagnostic for MietteView<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.code
            .then(|| Box::new(self.diag.code) as Box<dyn fmt::Display + 'b>)
    }

    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.diag
            .help
            .as_ref()
            .map(|h| Box::new(h.as_str()) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        self.source.as_ref().map(|s| s as &dyn miette::SourceCode)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        self.source.as_ref()?;
        let labels = self
            .labels
            .iter()
            .enumerate()
            .map(|(i, (start, len, text))| {
                if i == 0 {
                    miette::LabeledSpan::new_primary_with_span(Some(text.clone()), (*start, *len))
                } else {
                    miette::LabeledSpan::new_with_span(Some(text.clone()), (*start, *len))
                }
            });
        Some(Box::new(labels.collect::<Vec<_>>().into_iter()))
    }
}

/// Related spans further than this many lines from the main one are listed as notes instead
/// of being drawn (the excerpt would otherwise hold every line between them).
const DRAWN_RELATED_LINES: usize = 30;

/// Renders diagnostics as a user reads them: the class and message, the source excerpt with
/// the spans, the help; `colour` selects ANSI styling (off for tests and pipes). The stable
/// codes are left out ([`render_with_codes`] shows them; JSON outputs carry them).
pub fn render(diags: &[Diagnostic], sources: &SourceMap, colour: bool) -> String {
    render_report(diags, sources, colour, false)
}

/// [`render`] with each diagnostic's stable code above it (`tablog::parse::syntax`), as `-v`
/// shows them.
pub fn render_with_codes(diags: &[Diagnostic], sources: &SourceMap, colour: bool) -> String {
    render_report(diags, sources, colour, true)
}

fn render_report(diags: &[Diagnostic], sources: &SourceMap, colour: bool, code: bool) -> String {
    let theme = if colour {
        miette::GraphicalTheme::unicode()
    } else {
        miette::GraphicalTheme::unicode_nocolor()
    };
    let handler = miette::GraphicalReportHandler::new_themed(theme).with_width(100);
    let mut out = String::new();
    for diag in diags {
        let file = diag.span.and_then(|s| sources.try_get(s.file));
        // A span into a source this map lacks is shown without its source.
        let shown;
        let diag = if diag.span.is_some() && file.is_none() {
            shown = Diagnostic {
                span: None,
                related: Vec::new(),
                ..diag.clone()
            };
            &shown
        } else {
            diag
        };
        let mut noted: Vec<&(Span, String)> = Vec::new();
        let view = match (diag.span, file) {
            (Some(main), Some(file)) => {
                let main_line = sources.line_of(main);
                let mut spans = vec![(main.start as usize, main.len(), diag.label.clone())];
                for related in &diag.related {
                    let (span, text) = related;
                    if span.file != main.file {
                        continue;
                    }
                    if sources.line_of(*span).abs_diff(main_line) <= DRAWN_RELATED_LINES {
                        spans.push((span.start as usize, span.len(), text.clone()));
                    } else {
                        noted.push(related);
                    }
                }
                let offsets: Vec<(usize, usize)> = spans.iter().map(|&(s, l, _)| (s, l)).collect();
                let (source, moved) = excerpt::excerpt(&file.name, &file.text, &offsets);
                let labels = moved
                    .into_iter()
                    .zip(spans)
                    .map(|((s, l), (_, _, text))| (s, l, text))
                    .collect();
                MietteView {
                    diag,
                    code,
                    source: Some(source),
                    labels,
                }
            }
            _ => MietteView {
                diag,
                code,
                source: None,
                labels: Vec::new(),
            },
        };
        if handler.render_report(&mut out, &view).is_err() {
            out.push_str(&diag.headline());
            out.push('\n');
        }
        for (span, text) in noted {
            out.push_str(&format!(
                "  note: {} ({}:{})\n",
                text,
                file.map_or("", |f| f.name.as_str()),
                sources.line_of(*span)
            ));
        }
        for (span, text) in &diag.related {
            if Some(span.file) != diag.span.map(|s| s.file) {
                let Some(file) = sources.try_get(span.file) else {
                    continue;
                };
                out.push_str(&format!(
                    "  note: {} ({}:{})\n",
                    text,
                    file.name,
                    sources.line_of(*span)
                ));
            }
        }
    }
    out
}

/// The longest message a diagnostic keeps whole, in characters.
pub const MAX_MESSAGE_CHARS: usize = 2000;

/// `text`, or its first and last few hundred characters around `… (N characters left out) …`.
fn shortened(text: String) -> String {
    let count = text.chars().count();
    if count <= MAX_MESSAGE_CHARS {
        return text;
    }
    let keep = MAX_MESSAGE_CHARS / 4;
    let head: String = text.chars().take(keep).collect();
    let tail: String = text.chars().skip(count - keep).collect();
    format!("{head}… ({} characters left out) …{tail}", count - 2 * keep)
}
