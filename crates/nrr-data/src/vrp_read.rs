//! Reading CVRPLIB (TSPLIB-style) `.vrp` files into an [`Instance`].
//!
//! The reader is line based. Header lines are `KEY : value` (any spacing around the colon,
//! keys case-insensitive); a line that starts with a letter ends the current section. Section
//! data is checked entry by entry so that every error names the file, the line and the field.

use crate::DataError;
use nalgebra::Point2;
use nrr_core::{ExplicitMatrix, Instance, InstanceError, Metric};
use std::path::Path;

/// Reads a CVRPLIB `.vrp` file. See [`parse_vrp`] for what is accepted.
///
/// Bytes that are not valid UTF-8 (e.g. a Latin-1 `COMMENT`) are replaced, not rejected:
/// every field the reader uses is ASCII.
pub fn read_vrp(path: &Path) -> Result<Instance, DataError> {
    let bytes = std::fs::read(path).map_err(|source| DataError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_vrp(&String::from_utf8_lossy(&bytes), path)
}

/// Parses the text of a CVRPLIB `.vrp` file; `file` only labels error messages.
///
/// Supported: `TYPE : CVRP`, `DIMENSION`, `CAPACITY`, `EDGE_WEIGHT_TYPE` `EUC_2D`
/// ([`Metric::RoundedEuclidean`]) or `EXPLICIT` with `EDGE_WEIGHT_FORMAT` `FULL_MATRIX`,
/// `LOWER_ROW`, `UPPER_ROW`, `LOWER_DIAG_ROW`, `UPPER_DIAG_ROW` (or their `_COL` twins) and
/// numbers wrapped across lines in any way; `NODE_COORD_SECTION`, `DEMAND_SECTION`,
/// `EDGE_WEIGHT_SECTION`, `DEPOT_SECTION` (terminated by `-1`) and an optional `EOF`.
/// `NAME`, `COMMENT`, `DISPLAY_DATA_TYPE`, `VEHICLES` and unknown `KEY : value` lines are
/// ignored (the fleet is unlimited), as is a `DISPLAY_DATA_SECTION`.
///
/// Rejected with an error naming the line and field: other edge weight types (`GEO`,
/// `CEIL_2D`, ...), route-length limits (`DISTANCE`, `SERVICE_TIME`), a depot other than node 1
/// or more than one depot, node ids outside `1..=DIMENSION`, missing or repeated nodes,
/// non-finite coordinates, negative or non-integer demands, a demand above `CAPACITY`,
/// demands adding up past `u32::MAX`, coordinates or weights so large that a solution's cost
/// could pass 2^53 (costs would stop being exact), and missing headers or sections (those
/// errors have line 0). A customer demand of 0 is a visit that loads nothing.
///
/// Node `k` of the file becomes [`nrr_core::NodeId`] `k - 1`, so the depot is node 0.
///
/// ```
/// use std::path::Path;
/// use nrr_data::parse_vrp;
///
/// let text = "NAME : tiny\nTYPE : CVRP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\n\
///             CAPACITY : 5\nNODE_COORD_SECTION\n1 0 0\n2 3 4\n3 0 2.4\n\
///             DEMAND_SECTION\n1 0\n2 2\n3 3\nDEPOT_SECTION\n1\n-1\nEOF\n";
/// let inst = parse_vrp(text, Path::new("tiny.vrp"))?;
/// assert_eq!(inst.name(), "tiny");
/// assert_eq!(inst.num_customers(), 2);
/// assert_eq!(inst.dist(0, 1), 5.0);
/// assert_eq!(inst.demand(2), 3);
///
/// let err = parse_vrp(&text.replace("3 3\n", "3 -3\n"), Path::new("tiny.vrp")).unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "tiny.vrp:13: DEMAND_SECTION: demand \"-3\" of node 3 is not a non-negative integer"
/// );
/// # Ok::<(), nrr_data::DataError>(())
/// ```
pub fn parse_vrp(text: &str, file: &Path) -> Result<Instance, DataError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut parser = Parser {
        text_len: text.len(),
        ..Parser::default()
    };
    let mut last_line = 0;
    for (index, raw) in text.split('\n').enumerate() {
        let line = index + 1;
        let content = raw.trim();
        if content.is_empty() {
            continue;
        }
        last_line = line;
        match parser.line(line, content) {
            Ok(true) => {}
            Ok(false) => break,
            Err((field, message)) => return Err(DataError::parse(file, line, field, message)),
        }
    }
    parser.finish(file, last_line)
}

const COORDS: &str = "NODE_COORD_SECTION";
const DEMANDS: &str = "DEMAND_SECTION";
const WEIGHTS: &str = "EDGE_WEIGHT_SECTION";
const DEPOTS: &str = "DEPOT_SECTION";

/// How the distances are given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum WeightType {
    Euc2d,
    Explicit,
}

/// Layout of an `EDGE_WEIGHT_SECTION` (the `_COL` formats are the `_ROW` ones transposed,
/// which for a symmetric matrix is the opposite triangle).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum WeightFormat {
    Function,
    Full,
    LowerRow,
    UpperRow,
    LowerDiagRow,
    UpperDiagRow,
}

impl WeightFormat {
    fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "FUNCTION" => Self::Function,
            "FULL_MATRIX" => Self::Full,
            "LOWER_ROW" | "UPPER_COL" => Self::LowerRow,
            "UPPER_ROW" | "LOWER_COL" => Self::UpperRow,
            "LOWER_DIAG_ROW" | "UPPER_DIAG_COL" => Self::LowerDiagRow,
            "UPPER_DIAG_ROW" | "LOWER_DIAG_COL" => Self::UpperDiagRow,
            _ => return None,
        })
    }

    /// Number of entries for `n` nodes (`None` on overflow or for `FUNCTION`).
    fn entries(self, n: usize) -> Option<usize> {
        let strict = n.checked_mul(n.saturating_sub(1))? / 2;
        match self {
            Self::Function => None,
            Self::Full => n.checked_mul(n),
            Self::LowerRow | Self::UpperRow => Some(strict),
            Self::LowerDiagRow | Self::UpperDiagRow => strict.checked_add(n),
        }
    }
}

/// The section whose data lines are being read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Section {
    Coords,
    Demands,
    Weights,
    Depots,
    /// A section without meaning for the model (`DISPLAY_DATA_SECTION`).
    Skip,
}

impl Section {
    fn name(self) -> &'static str {
        match self {
            Self::Coords => COORDS,
            Self::Demands => DEMANDS,
            Self::Weights => WEIGHTS,
            Self::Depots => DEPOTS,
            Self::Skip => "DISPLAY_DATA_SECTION",
        }
    }
}

/// A value together with the line it came from.
type Lined<T> = Option<(T, usize)>;

/// An error message and the field it concerns, for the line being read.
type LineError = (String, String);

/// Per-node data of a section, with the line of each entry (0 = not given yet).
struct NodeTable<T> {
    values: Vec<T>,
    lines: Vec<usize>,
    count: usize,
}

impl<T: Copy + Default> NodeTable<T> {
    fn new(nodes: usize) -> Self {
        Self {
            values: vec![T::default(); nodes],
            lines: vec![0; nodes],
            count: 0,
        }
    }

    /// 1-based id of the first node without an entry.
    fn first_missing(&self) -> usize {
        self.lines.iter().position(|&l| l == 0).map_or(0, |i| i + 1)
    }
}

#[derive(Default)]
struct Parser {
    text_len: usize,
    name: Option<String>,
    dimension: Lined<usize>,
    capacity: Lined<u32>,
    weight_type: Lined<WeightType>,
    weight_format: Lined<WeightFormat>,
    coords: Option<NodeTable<[f64; 2]>>,
    demands: Option<NodeTable<u32>>,
    /// Edge weights in file order, with their lines.
    weights: Option<Vec<(f64, usize)>>,
    /// Depot ids read so far and whether the `-1` was seen.
    depots: Option<(Vec<usize>, bool)>,
    current: Option<Section>,
    section_lines: [usize; 5],
}

impl Parser {
    fn dim(&self) -> usize {
        self.dimension.map_or(0, |d| d.0)
    }

    /// Handles one non-empty, trimmed line; `Ok(false)` after `EOF`.
    fn line(&mut self, line: usize, content: &str) -> Result<bool, LineError> {
        if !content
            .as_bytes()
            .first()
            .is_some_and(u8::is_ascii_alphabetic)
        {
            let Some(section) = self.current else {
                let message = format!(
                    "unexpected data outside a section: \"{}\"",
                    excerpt(content)
                );
                return Err(("data".into(), message));
            };
            self.data_line(section, line, content)
                .map_err(on(section.name()))?;
            return Ok(true);
        }
        let (key, value) = match content.split_once(':') {
            Some((k, v)) => (k.trim(), v.trim()),
            None => (content, ""),
        };
        let key = key.to_ascii_uppercase();
        if let Some(section) = self.current.take() {
            self.end_section(section, "ends")
                .map_err(on(section.name()))?;
        }
        if key == "EOF" {
            return Ok(false);
        }
        if key.ends_with("_SECTION") {
            self.start_section(&key, line).map_err(on(&key))?;
        } else if content.contains(':') {
            self.header(&key, value, line).map_err(on(&key))?;
        } else {
            let message = format!(
                "expected `KEY : value` or a section name, found \"{}\"",
                excerpt(content)
            );
            return Err(("header".into(), message));
        }
        Ok(true)
    }

    fn header(&mut self, key: &str, value: &str, line: usize) -> Result<(), String> {
        let upper = value.to_ascii_uppercase();
        let twice = |first: Option<usize>| match first {
            Some(first) => Err(format!("given twice (first on line {first})")),
            None => Ok(()),
        };
        match key {
            "NAME" if self.name.is_none() => self.name = Some(value.to_string()),
            "TYPE" if upper != "CVRP" => {
                return Err(format!(
                    "unsupported problem type \"{}\" (only CVRP)",
                    excerpt(value)
                ));
            }
            "DIMENSION" => {
                twice(self.dimension.map(|d| d.1))?;
                let dim = match value.parse::<usize>() {
                    Ok(d) if d >= 2 => d,
                    _ => {
                        return Err(format!(
                            "\"{}\" is not an integer >= 2 (the depot and at least one customer)",
                            excerpt(value)
                        ));
                    }
                };
                // Every node needs a demand line of at least 3 bytes: refuse absurd sizes
                // before allocating for them.
                if dim > self.text_len / 3 + 1 {
                    let bytes = self.text_len;
                    return Err(format!("{dim} nodes cannot fit in a file of {bytes} bytes"));
                }
                self.dimension = Some((dim, line));
            }
            "CAPACITY" => {
                twice(self.capacity.map(|c| c.1))?;
                match value.parse::<u32>() {
                    Ok(c) if c > 0 => self.capacity = Some((c, line)),
                    _ => return Err(format!("\"{}\" is not a positive integer", excerpt(value))),
                }
            }
            "EDGE_WEIGHT_TYPE" => {
                twice(self.weight_type.map(|t| t.1))?;
                let t = match upper.as_str() {
                    "EUC_2D" => WeightType::Euc2d,
                    "EXPLICIT" => WeightType::Explicit,
                    _ => {
                        return Err(format!(
                            "unsupported edge weight type \"{}\" (supported: EUC_2D, EXPLICIT)",
                            excerpt(value)
                        ));
                    }
                };
                self.weight_type = Some((t, line));
            }
            "EDGE_WEIGHT_FORMAT" => {
                twice(self.weight_format.map(|f| f.1))?;
                let Some(f) = WeightFormat::from_name(&upper) else {
                    return Err(format!(
                        "unsupported edge weight format \"{}\" (supported: FULL_MATRIX, \
                         LOWER_ROW, UPPER_ROW, LOWER_DIAG_ROW, UPPER_DIAG_ROW)",
                        excerpt(value)
                    ));
                };
                self.weight_format = Some((f, line));
            }
            "NODE_COORD_TYPE" if upper != "TWOD_COORDS" && upper != "NO_COORDS" => {
                return Err(format!(
                    "unsupported node coordinate type \"{}\" (only TWOD_COORDS)",
                    excerpt(value)
                ));
            }
            "DISTANCE" | "SERVICE_TIME" => {
                return Err(
                    "unsupported: route-length limits and service times are not modelled".into(),
                );
            }
            // COMMENT, DISPLAY_DATA_TYPE, VEHICLES and anything unknown carry no constraint
            // the model needs.
            _ => {}
        }
        Ok(())
    }

    fn start_section(&mut self, key: &str, line: usize) -> Result<(), String> {
        let section = match key {
            COORDS => Section::Coords,
            DEMANDS => Section::Demands,
            WEIGHTS => Section::Weights,
            DEPOTS => Section::Depots,
            "DISPLAY_DATA_SECTION" => Section::Skip,
            _ => {
                return Err(
                    "unsupported section (expected NODE_COORD_SECTION, DEMAND_SECTION, \
                            EDGE_WEIGHT_SECTION or DEPOT_SECTION)"
                        .into(),
                );
            }
        };
        if let Some(slot) = self.section_lines.get_mut(section as usize) {
            if *slot != 0 {
                return Err(format!("given twice (first on line {slot})"));
            }
            *slot = line;
        }
        let Some((dim, _)) = self.dimension else {
            return Err("DIMENSION must be given before the section".into());
        };
        match section {
            Section::Coords => self.coords = Some(NodeTable::new(dim)),
            Section::Demands => self.demands = Some(NodeTable::new(dim)),
            Section::Depots => self.depots = Some((Vec::new(), false)),
            Section::Weights => {
                match self.weight_type {
                    Some((WeightType::Explicit, _)) => {}
                    Some((WeightType::Euc2d, l)) => {
                        return Err(format!(
                            "EDGE_WEIGHT_TYPE is EUC_2D (line {l}), not EXPLICIT"
                        ));
                    }
                    None => {
                        return Err(
                            "EDGE_WEIGHT_TYPE : EXPLICIT must come before the section".into()
                        );
                    }
                }
                match self.weight_format {
                    Some((WeightFormat::Function, l)) => {
                        return Err(format!(
                            "EDGE_WEIGHT_FORMAT is FUNCTION (line {l}), not a matrix"
                        ));
                    }
                    Some(_) => {}
                    None => {
                        return Err("EDGE_WEIGHT_FORMAT must be given before the section".into());
                    }
                }
                self.weights = Some(Vec::new());
            }
            Section::Skip => {}
        }
        self.current = Some(section);
        Ok(())
    }

    /// Checks that a section is complete; `how` says how it ended, for the message.
    fn end_section(&self, section: Section, how: &str) -> Result<(), String> {
        let dim = self.dim();
        let table = match section {
            Section::Coords => self.coords.as_ref().map(|t| (t.count, t.first_missing())),
            Section::Demands => self.demands.as_ref().map(|t| (t.count, t.first_missing())),
            _ => None,
        };
        if let Some((count, missing)) = table
            && count < dim
        {
            return Err(format!(
                "section {how} after {count} of {dim} nodes (DIMENSION); node {missing} is missing"
            ));
        }
        if let (Section::Weights, Some(w), Some((format, _))) =
            (section, &self.weights, self.weight_format)
        {
            let expected = format.entries(dim).unwrap_or(0);
            if w.len() < expected {
                return Err(format!(
                    "section {how} after {} of the {expected} entries of a {format:?} matrix \
                     with DIMENSION {dim}",
                    w.len()
                ));
            }
        }
        if section == Section::Depots && !self.depots.as_ref().is_some_and(|d| d.1) {
            return Err(format!("section {how} without the closing -1"));
        }
        Ok(())
    }

    fn data_line(&mut self, section: Section, line: usize, content: &str) -> Result<(), String> {
        let dim = self.dim();
        let mut tokens = content.split_ascii_whitespace();
        let fields = || content.split_ascii_whitespace().count();
        match section {
            Section::Coords => {
                let (Some(id), Some(x), Some(y), None) =
                    (tokens.next(), tokens.next(), tokens.next(), tokens.next())
                else {
                    return Err(format!("expected `node x y`, found {} fields", fields()));
                };
                let node = node_id(id, dim)?;
                let coordinate = |token: &str| match token.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(format!(
                        "coordinate \"{}\" of node {node} is not a finite number",
                        excerpt(token)
                    )),
                };
                let xy = [coordinate(x)?, coordinate(y)?];
                self.coords
                    .as_mut()
                    .map_or(Ok(()), |t| store(t, node, xy, line))
            }
            Section::Demands => {
                let (Some(id), Some(d), None) = (tokens.next(), tokens.next(), tokens.next())
                else {
                    return Err(format!("expected `node demand`, found {} fields", fields()));
                };
                let node = node_id(id, dim)?;
                let Ok(demand) = d.parse::<u32>() else {
                    return Err(format!(
                        "demand \"{}\" of node {node} is not a non-negative integer",
                        excerpt(d)
                    ));
                };
                self.demands
                    .as_mut()
                    .map_or(Ok(()), |t| store(t, node, demand, line))
            }
            Section::Weights => {
                let format = self.weight_format.map(|f| f.0);
                let expected = format.and_then(|f| f.entries(dim)).unwrap_or(0);
                let Some(weights) = self.weights.as_mut() else {
                    return Ok(());
                };
                for token in tokens {
                    let value = match token.parse::<f64>() {
                        Ok(v) if v.is_finite() && v >= 0.0 => v,
                        _ => {
                            return Err(format!(
                                "edge weight \"{}\" is not a finite non-negative number",
                                excerpt(token)
                            ));
                        }
                    };
                    if weights.len() >= expected {
                        return Err(format!(
                            "more than the {expected} entries expected for DIMENSION {dim}"
                        ));
                    }
                    weights.push((value, line));
                }
                Ok(())
            }
            Section::Depots => {
                let Some((depots, closed)) = self.depots.as_mut() else {
                    return Ok(());
                };
                for token in tokens {
                    if *closed {
                        return Err("data after the closing -1".into());
                    }
                    if token == "-1" {
                        if depots.is_empty() {
                            return Err("no depot given before -1".into());
                        }
                        *closed = true;
                        continue;
                    }
                    let node = match token.parse::<usize>() {
                        Ok(n) if (1..=dim).contains(&n) => n,
                        _ => {
                            return Err(format!(
                                "depot \"{}\" is not a node id in 1..={dim} or the closing -1",
                                excerpt(token)
                            ));
                        }
                    };
                    if node != 1 {
                        return Err(format!(
                            "unsupported: the depot must be node 1, found node {node}"
                        ));
                    }
                    if !depots.is_empty() {
                        return Err("unsupported: only a single depot (node 1) is supported".into());
                    }
                    depots.push(node);
                }
                Ok(())
            }
            Section::Skip => Ok(()),
        }
    }

    /// Checks the whole file and builds the instance; `last_line` is the last non-empty line.
    fn finish(mut self, file: &Path, last_line: usize) -> Result<Instance, DataError> {
        if let Some(section) = self.current.take() {
            self.end_section(section, "is cut off: the file ends")
                .map_err(|m| DataError::parse(file, last_line, section.name(), m))?;
        }
        let missing = |field: &str, what: &str| DataError::parse(file, 0, field, what);
        let Some((dim, _)) = self.dimension else {
            return Err(missing("DIMENSION", "missing"));
        };
        let Some((capacity, _)) = self.capacity else {
            return Err(missing("CAPACITY", "missing"));
        };
        let Some((weight_type, _)) = self.weight_type else {
            return Err(missing("EDGE_WEIGHT_TYPE", "missing"));
        };
        let Some(demands) = self.demands.take() else {
            return Err(missing(DEMANDS, "missing"));
        };
        if self.depots.is_none() {
            return Err(missing(DEPOTS, "missing"));
        }
        check_demands(&demands, capacity)
            .map_err(|(line, m)| DataError::parse(file, line, DEMANDS, m))?;

        let name = self.name.take().unwrap_or_else(|| {
            file.file_stem()
                .map_or_else(|| "unnamed".into(), |s| s.to_string_lossy().into_owned())
        });
        let coord_lines = self.coords.as_ref().map(|t| t.lines.clone());
        let coords: Option<Vec<Point2<f64>>> = self
            .coords
            .take()
            .map(|t| t.values.iter().map(|&[x, y]| Point2::new(x, y)).collect());
        let weights = self.weights.take();
        // The section and line that a range error of the instance is about.
        let range_error = |e: &InstanceError| match *e {
            InstanceError::CoordinateRange { node, .. } => coord_lines
                .as_ref()
                .map(|lines| (COORDS, lines[node as usize])),
            InstanceError::WeightRange { max_edge, .. } => weights
                .as_ref()
                .and_then(|w| w.iter().find(|(v, _)| *v == max_edge))
                .map(|&(_, line)| (WEIGHTS, line)),
            _ => None,
        };
        let demands = demands.values;
        let built = match (weight_type, coords) {
            (WeightType::Euc2d, None) => {
                return Err(missing(
                    COORDS,
                    "missing (required by EDGE_WEIGHT_TYPE EUC_2D)",
                ));
            }
            (WeightType::Euc2d, Some(c)) => {
                Instance::new(name, c, demands, capacity, Metric::RoundedEuclidean)
            }
            (WeightType::Explicit, coords) => {
                let Some(weights) = &weights else {
                    return Err(missing(
                        WEIGHTS,
                        "missing (required by EDGE_WEIGHT_TYPE EXPLICIT)",
                    ));
                };
                let format = self.weight_format.map_or(WeightFormat::LowerRow, |f| f.0);
                let lower = lower_triangle(weights, format, dim)
                    .map_err(|(line, m)| DataError::parse(file, line, WEIGHTS, m))?;
                let matrix = ExplicitMatrix::from_lower_row(dim, lower);
                matrix.and_then(|m| match coords {
                    Some(c) => Instance::new(name, c, demands, capacity, Metric::Explicit(m)),
                    None => Instance::from_matrix(name, m, demands, capacity),
                })
            }
        };
        built.map_err(|source| match range_error(&source) {
            Some((field, line)) => DataError::parse(file, line, field, source.to_string()),
            None => DataError::Instance {
                file: file.to_path_buf(),
                source,
            },
        })
    }
}

/// Attaches the field to a message about the current line.
fn on(field: &str) -> impl FnOnce(String) -> LineError + '_ {
    move |message| (excerpt(field), message)
}

/// Parses a node id in `1..=dim`, returning it 1-based.
fn node_id(token: &str, dim: usize) -> Result<usize, String> {
    match token.parse::<usize>() {
        Ok(n) if (1..=dim).contains(&n) => Ok(n),
        _ => Err(format!(
            "node id \"{}\" is not an integer in 1..={dim} (DIMENSION)",
            excerpt(token)
        )),
    }
}

/// The first demand the model cannot take, with its line.
fn check_demands(demands: &NodeTable<u32>, capacity: u32) -> Result<(), (usize, String)> {
    let mut total = 0u64;
    for (index, (&demand, &line)) in demands.values.iter().zip(&demands.lines).enumerate() {
        let node = index + 1;
        total += u64::from(demand);
        let problem = if node == 1 && demand != 0 {
            format!("the depot (node 1) has demand {demand}, expected 0")
        } else if total > u64::from(u32::MAX) {
            format!(
                "the demands up to node {node} add up to {total}, more than {} (u32), the range \
                 route loads are computed in",
                u32::MAX
            )
        } else if demand > capacity {
            format!("demand {demand} of node {node} exceeds the CAPACITY {capacity}")
        } else {
            continue;
        };
        return Err((line, problem));
    }
    Ok(())
}

/// Turns the weights read (in `format`'s order) into the strict lower triangle, checking the
/// entry count and, for `FULL_MATRIX`, symmetry. Errors come with the line concerned.
fn lower_triangle(
    weights: &[(f64, usize)],
    format: WeightFormat,
    n: usize,
) -> Result<Vec<f64>, (usize, String)> {
    let expected = format.entries(n).filter(|&e| e == weights.len());
    let strict = WeightFormat::LowerRow
        .entries(n)
        .filter(|_| expected.is_some());
    let Some(strict) = strict else {
        let line = weights.last().map_or(0, |w| w.1);
        return Err((
            line,
            format!("{} entries do not fit DIMENSION {n}", weights.len()),
        ));
    };
    let mut lower = vec![0.0; strict];
    let at = |i: usize, j: usize| weights.get(i * n + j).copied().unwrap_or((0.0, 0));
    let mut k = 0usize;
    let mut next = || {
        let w = weights.get(k).map_or(0.0, |w| w.0);
        k += 1;
        w
    };
    for i in 0..n {
        match format {
            WeightFormat::Function => {}
            WeightFormat::Full => {
                for j in 0..i {
                    let ((v, line), (u, _)) = (at(i, j), at(j, i));
                    if v != u {
                        return Err((
                            line,
                            format!(
                                "the matrix is not symmetric: d({i},{j}) = {v} but \
                                 d({j},{i}) = {u} (0-based nodes)"
                            ),
                        ));
                    }
                    set(&mut lower, i, j, v);
                }
            }
            WeightFormat::LowerRow | WeightFormat::LowerDiagRow => {
                for j in 0..i {
                    set(&mut lower, i, j, next());
                }
                if format == WeightFormat::LowerDiagRow {
                    next();
                }
            }
            WeightFormat::UpperRow | WeightFormat::UpperDiagRow => {
                if format == WeightFormat::UpperDiagRow {
                    next();
                }
                for j in i + 1..n {
                    set(&mut lower, j, i, next());
                }
            }
        }
    }
    Ok(lower)
}

/// Stores `d(i, j)` for `j < i` in the strict lower triangle.
fn set(lower: &mut [f64], i: usize, j: usize, v: f64) {
    if let Some(slot) = lower.get_mut(i * (i - 1) / 2 + j) {
        *slot = v;
    }
}

/// Stores an entry for 1-based `node`; a repeated node is an error.
fn store<T>(table: &mut NodeTable<T>, node: usize, value: T, line: usize) -> Result<(), String> {
    let index = node.saturating_sub(1);
    match table.lines.get(index) {
        Some(&first) if first != 0 => Err(format!(
            "node {node} is given twice (first on line {first})"
        )),
        Some(_) => {
            if let (Some(v), Some(l)) = (table.values.get_mut(index), table.lines.get_mut(index)) {
                *v = value;
                *l = line;
                table.count += 1;
            }
            Ok(())
        }
        None => Ok(()),
    }
}

/// At most 40 characters of untrusted text, for messages.
pub(crate) fn excerpt(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if out.len() < s.len() {
        out.push('…');
    }
    out
}
