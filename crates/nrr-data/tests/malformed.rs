//! Malformed `.vrp` and `.sol` input: every problem is an error naming the line and field,
//! and no input makes the readers panic.

use nrr_data::{DataError, parse_sol, parse_vrp};
use proptest::prelude::*;
use std::path::Path;

/// A valid file. Node `k`'s coordinates are on line `7 + k`, its demand on line `13 + k`.
const VALID: &str = "NAME : small
COMMENT : colons: inside (a: b)
TYPE : CVRP
DIMENSION : 5
EDGE_WEIGHT_TYPE : EUC_2D
CAPACITY : 10
NODE_COORD_SECTION
1 0 0
2 1 1
3 2 2
4 3 3
5 4 4
DEMAND_SECTION
1 0
2 3
3 4
4 5
5 6
DEPOT_SECTION
1
-1
EOF
";

fn parse(text: &str) -> Result<nrr_core::Instance, DataError> {
    parse_vrp(text, Path::new("small.vrp"))
}

/// The error message for `text`, which must fail as a parse error at `line` in `field`.
fn parse_error(text: &str, line: usize, field: &str) -> String {
    match parse(text) {
        Err(e @ DataError::Parse { .. }) => {
            let msg = e.to_string();
            let prefix = format!("small.vrp:{line}: {field}: ");
            assert!(
                msg.starts_with(&prefix),
                "expected `{prefix}...`, got `{msg}`"
            );
            msg
        }
        other => panic!("expected a parse error at line {line} ({field}), got {other:?}"),
    }
}

/// `VALID` with line `line` (1-based) replaced by `with` (`None` deletes it).
fn edit(line: usize, with: Option<&str>) -> String {
    let mut out = String::new();
    for (i, l) in VALID.lines().enumerate() {
        if i + 1 == line {
            if let Some(w) = with {
                out.push_str(w);
                out.push('\n');
            }
        } else {
            out.push_str(l);
            out.push('\n');
        }
    }
    out
}

#[test]
fn the_base_file_is_valid_in_any_layout() {
    let inst = parse(VALID).unwrap();
    assert_eq!(
        (inst.num_customers(), inst.capacity(), inst.demand(4)),
        (4, 10, 6)
    );
    // Tabs, `KEY: value`, CRLF, trailing blanks, no EOF, lower-case keys.
    let messy = VALID
        .replace(" : ", ":\t")
        .replace('\n', " \t\r\n")
        .replace("EOF", "")
        .replace("CAPACITY", "capacity");
    assert_eq!(parse(&messy).unwrap(), inst);
}

#[test]
fn truncated_inside_node_coord_section() {
    let cut = VALID.find("4 3 3").unwrap();
    let msg = parse_error(&VALID[..cut], 10, "NODE_COORD_SECTION");
    assert!(
        msg.contains("3 of 5 nodes") && msg.contains("node 4 is missing"),
        "{msg}"
    );
    // Cut in the middle of a line.
    let msg = parse_error(&VALID[..cut + 3], 11, "NODE_COORD_SECTION");
    assert!(msg.contains("expected `node x y`, found 2 fields"), "{msg}");
}

#[test]
fn missing_sections_and_headers() {
    let no_demands: String = VALID
        .lines()
        .enumerate()
        .filter(|(i, _)| !(12..18).contains(i))
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    let msg = parse_error(&no_demands, 0, "DEMAND_SECTION");
    assert!(msg.contains("missing"), "{msg}");
    let msg = parse_error(&edit(6, None), 0, "CAPACITY");
    assert!(msg.contains("missing"), "{msg}");
    parse_error(&edit(5, None), 0, "EDGE_WEIGHT_TYPE");
    parse_error(&edit(4, None), 6, "NODE_COORD_SECTION");
    let msg = parse_error(&edit(21, None), 21, "DEPOT_SECTION");
    assert!(msg.contains("-1"), "{msg}");
    let no_depot = VALID.replace("DEPOT_SECTION\n1\n-1\n", "");
    parse_error(&no_depot, 0, "DEPOT_SECTION");
    let no_coords = VALID
        .replace("NODE_COORD_SECTION\n", "")
        .replace("1 0 0\n2 1 1\n3 2 2\n4 3 3\n5 4 4\n", "");
    parse_error(&no_coords, 0, "NODE_COORD_SECTION");
}

#[test]
fn bad_demands_name_their_line() {
    let msg = parse_error(&edit(16, Some("3 -4")), 16, "DEMAND_SECTION");
    assert!(
        msg.ends_with("demand \"-4\" of node 3 is not a non-negative integer"),
        "{msg}"
    );
    let msg = parse_error(&edit(16, Some("3 four")), 16, "DEMAND_SECTION");
    assert!(msg.contains("\"four\""), "{msg}");
    parse_error(&edit(16, Some("3 4.5")), 16, "DEMAND_SECTION");
    let msg = parse_error(&edit(17, Some("4 11")), 17, "DEMAND_SECTION");
    assert!(
        msg.contains("demand 11 of node 4 exceeds the CAPACITY 10"),
        "{msg}"
    );
    let msg = parse_error(&edit(14, Some("1 2")), 14, "DEMAND_SECTION");
    assert!(msg.contains("depot"), "{msg}");
    parse_error(&edit(15, Some("2 3 7")), 15, "DEMAND_SECTION");
    parse_error(&edit(15, Some("2 99999999999")), 15, "DEMAND_SECTION");
}

#[test]
fn a_zero_demand_customer_is_a_valid_visit() {
    let inst = parse(&edit(15, Some("2 0"))).unwrap();
    assert_eq!(inst.demand(1), 0);
    assert_eq!(inst.total_demand(), 15);
}

#[test]
fn numbers_at_the_edges_are_errors_naming_the_field() {
    // Demands that each fit the capacity but add up past u32: the line where the sum passes.
    let max = u32::MAX;
    let wide = VALID.replace("CAPACITY : 10", &format!("CAPACITY : {max}"));
    let edit_wide = |line: usize, with: &str| {
        let mut lines: Vec<&str> = wide.lines().collect();
        lines[line - 1] = with;
        lines.join("\n") + "\n"
    };
    let big = format!("3 {}", max - 5);
    let msg = parse_error(&edit_wide(16, &big), 17, "DEMAND_SECTION");
    assert!(
        msg.contains("up to node 4 add up to") && msg.contains("u32"),
        "{msg}"
    );
    let fits = format!("3 {}", max - 14);
    assert_eq!(
        parse(&edit_wide(16, &fits)).unwrap().total_demand(),
        u64::from(max)
    );
    parse_error(&edit_wide(6, "CAPACITY : 4294967296"), 6, "CAPACITY");

    // Coordinates up to 1e9 give exact costs; far beyond, the node's line is named.
    let inst = parse(&edit(9, Some("2 1e9 -1e9"))).unwrap();
    assert_eq!(inst.dist(0, 1), (2f64.sqrt() * 1e9).round());
    let msg = parse_error(&edit(10, Some("3 4e15 0")), 10, "NODE_COORD_SECTION");
    assert!(msg.contains("node 2") && msg.contains("2^53"), "{msg}");
}

#[test]
fn dimension_mismatch() {
    let more = VALID.replace("DIMENSION : 5", "DIMENSION : 6");
    let msg = parse_error(&more, 13, "NODE_COORD_SECTION");
    assert!(
        msg.contains("5 of 6 nodes") && msg.contains("node 6 is missing"),
        "{msg}"
    );
    let fewer = VALID.replace("DIMENSION : 5", "DIMENSION : 4");
    let msg = parse_error(&fewer, 12, "NODE_COORD_SECTION");
    assert!(
        msg.contains("node id \"5\" is not an integer in 1..=4"),
        "{msg}"
    );
    let msg = parse_error(&edit(10, Some("2 2 2")), 10, "NODE_COORD_SECTION");
    assert!(
        msg.contains("node 2 is given twice (first on line 9)"),
        "{msg}"
    );
    let msg = parse_error(&edit(17, None), 18, "DEMAND_SECTION");
    assert!(msg.contains("node 4 is missing"), "{msg}");
    let huge = VALID.replace("DIMENSION : 5", "DIMENSION : 999999999999");
    parse_error(&huge, 4, "DIMENSION");
    parse_error(
        &VALID.replace("DIMENSION : 5", "DIMENSION : 1"),
        4,
        "DIMENSION",
    );
    parse_error(
        &VALID.replace("DIMENSION : 5", "DIMENSION : five"),
        4,
        "DIMENSION",
    );
    let twice = VALID.replace("CAPACITY : 10", "CAPACITY : 10\nDIMENSION : 5");
    let msg = parse_error(&twice, 7, "DIMENSION");
    assert!(msg.contains("first on line 4"), "{msg}");
}

#[test]
fn bad_coordinates() {
    for bad in ["NaN", "inf", "-infinity", "1,5", "x"] {
        let msg = parse_error(
            &edit(10, Some(&format!("3 {bad} 2"))),
            10,
            "NODE_COORD_SECTION",
        );
        assert!(
            msg.contains(&format!("coordinate \"{bad}\" of node 3")),
            "{msg}"
        );
    }
    parse_error(&edit(10, Some("3 2 2 2")), 10, "NODE_COORD_SECTION");
    parse_error(&edit(10, Some("0 2 2")), 10, "NODE_COORD_SECTION");
    parse_error(&edit(10, Some("-3 2 2")), 10, "NODE_COORD_SECTION");
}

#[test]
fn unsupported_headers() {
    for bad in ["GEO", "CEIL_2D", "FOO", "EXACT_2D"] {
        let text = VALID.replace("EUC_2D", bad);
        let msg = parse_error(&text, 5, "EDGE_WEIGHT_TYPE");
        assert!(
            msg.contains(&format!("unsupported edge weight type \"{bad}\"")),
            "{msg}"
        );
    }
    parse_error(&VALID.replace("CVRP", "CVRPTW"), 3, "TYPE");
    parse_error(
        &VALID.replace("CAPACITY : 10", "CAPACITY : 0"),
        6,
        "CAPACITY",
    );
    parse_error(
        &VALID.replace("CAPACITY : 10", "CAPACITY : -10"),
        6,
        "CAPACITY",
    );
    let limited = VALID.replace("CAPACITY : 10", "CAPACITY : 10\nDISTANCE : 50");
    parse_error(&limited, 7, "DISTANCE");
    parse_error(
        &edit(7, Some("FIXED_EDGES_SECTION")),
        7,
        "FIXED_EDGES_SECTION",
    );
    parse_error(&edit(2, Some("just some words")), 2, "header");
    parse_error(&edit(2, Some("12 13")), 2, "data");
    let explicit = VALID.replace("EUC_2D", "EXPLICIT");
    parse_error(&explicit, 0, "EDGE_WEIGHT_SECTION");
    let no_format = explicit.replace(
        "NODE_COORD_SECTION",
        "EDGE_WEIGHT_SECTION\n1 2 3 4 5 6 7 8 9 10\nNODE_COORD_SECTION",
    );
    parse_error(&no_format, 7, "EDGE_WEIGHT_SECTION");
    let weights_for_euc = VALID.replace(
        "NODE_COORD_SECTION",
        "EDGE_WEIGHT_SECTION\n1\nNODE_COORD_SECTION",
    );
    parse_error(&weights_for_euc, 7, "EDGE_WEIGHT_SECTION");
    let twice = VALID.replace("EOF", "DEMAND_SECTION\n1 0");
    parse_error(&twice, 22, "DEMAND_SECTION");
}

#[test]
fn depots_other_than_node_one_are_unsupported() {
    let msg = parse_error(&edit(20, Some("2")), 20, "DEPOT_SECTION");
    assert!(
        msg.contains("unsupported") && msg.contains("node 1"),
        "{msg}"
    );
    let msg = parse_error(&edit(20, Some("1 2")), 20, "DEPOT_SECTION");
    assert!(msg.contains("unsupported"), "{msg}");
    parse_error(&edit(20, Some("1 1")), 20, "DEPOT_SECTION");
    parse_error(&edit(20, Some("-1")), 20, "DEPOT_SECTION");
    parse_error(&edit(21, Some("-1 7")), 21, "DEPOT_SECTION");
    parse_error(&edit(20, Some("x")), 20, "DEPOT_SECTION");
}

#[test]
fn garbage_in_sol_files() {
    let file = Path::new("g.sol");
    let err = |text: &str| parse_sol(text, file).unwrap_err().to_string();
    let msg = err("Route #1: 1 2\nRoute #2: 3 x 4\nCost 10\n");
    assert_eq!(
        msg,
        "g.sol:2: Route #2: customer \"x\" is not a non-negative integer"
    );
    let msg = err("Route #1: 1 -2\n");
    assert!(msg.starts_with("g.sol:1: Route #1:"), "{msg}");
    let msg = err("Route #1: 1 2\nCost ten\n");
    assert!(msg.starts_with("g.sol:2: Cost:"), "{msg}");
    let msg = err("Route #1: 1\nCost 3\nCost 4\n");
    assert!(
        msg.starts_with("g.sol:3: Cost:") && msg.contains("twice"),
        "{msg}"
    );
    assert!(err("Route 1 2 3\n").starts_with("g.sol:1: Route:"));
    assert!(err("Route #a: 1 2 3\n").starts_with("g.sol:1: Route:"));
    assert!(err("Route #1: 1\n4 5 6\n").starts_with("g.sol:2: line:"));

    // A missing Cost line is fine; so are blank lines, CRLF and other `Key value` lines.
    let sol = parse_sol(
        "\r\nROUTE #1: 1 2 \r\n\r\nroute #2:\t3\r\nTime 1.5\r\n",
        file,
    )
    .unwrap();
    assert_eq!(sol.cost, None);
    assert_eq!(sol.solution.routes(), &[vec![1, 2], vec![3]]);
    let sol = parse_sol("Route #1: 1\nCOST: 12.25\n", file).unwrap();
    assert_eq!(sol.cost, Some(12.25));
}

/// One random edit of a valid file.
#[derive(Debug, Clone)]
enum Mutation {
    Truncate(usize),
    DeleteLine(usize),
    ReplaceLine(usize, String),
    InsertLine(usize, String),
    SwapLines(usize, usize),
    ReplaceByte(usize, u8),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let junk = prop_oneof![
        "[A-Z_]{1,20}( ?: ?[A-Z0-9_ ]{0,10})?",
        "-?[0-9]{1,12}( -?[0-9.eE+-]{1,8}){0,4}",
        "[ -~]{0,30}",
        Just("NaN inf -1".to_string()),
    ];
    prop_oneof![
        (0..VALID.len()).prop_map(Mutation::Truncate),
        (0..22usize).prop_map(Mutation::DeleteLine),
        (0..22usize, junk.clone()).prop_map(|(l, s)| Mutation::ReplaceLine(l, s)),
        (0..23usize, junk).prop_map(|(l, s)| Mutation::InsertLine(l, s)),
        (0..22usize, 0..22usize).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        (0..VALID.len(), any::<u8>()).prop_map(|(i, b)| Mutation::ReplaceByte(i, b)),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    match m {
        Mutation::Truncate(n) => return text.get(..*n).unwrap_or(text).to_string(),
        Mutation::ReplaceByte(i, b) => {
            let mut bytes = text.as_bytes().to_vec();
            if let Some(slot) = bytes.get_mut(*i) {
                *slot = *b;
            }
            return String::from_utf8_lossy(&bytes).into_owned();
        }
        Mutation::DeleteLine(l) if *l < lines.len() => {
            lines.remove(*l);
        }
        Mutation::ReplaceLine(l, s) if *l < lines.len() => lines[*l] = s.clone(),
        Mutation::InsertLine(l, s) if *l <= lines.len() => lines.insert(*l, s.clone()),
        Mutation::SwapLines(a, b) if *a < lines.len() && *b < lines.len() => lines.swap(*a, *b),
        _ => {}
    }
    lines.join("\n")
}

proptest! {
    #[test]
    fn mutated_files_never_panic(mutations in prop::collection::vec(mutation(), 1..4)) {
        let text = mutations.iter().fold(VALID.to_string(), |t, m| apply(&t, m));
        if let Err(e) = parse(&text) {
            let msg = e.to_string();
            prop_assert!(msg.starts_with("small.vrp"), "{}", msg);
        }
    }

    #[test]
    fn explicit_files_never_panic(
        dim in 2usize..6,
        format in prop::sample::select(vec!["LOWER_ROW", "UPPER_ROW", "FULL_MATRIX", "LOWER_DIAG_ROW", "UPPER_DIAG_ROW"]),
        weights in prop::collection::vec(0u32..20, 0..30),
    ) {
        let w: Vec<String> = weights.iter().map(u32::to_string).collect();
        let demands: String = (1..=dim).map(|i| format!("{i} {}\n", u32::from(i > 1))).collect();
        let text = format!(
            "DIMENSION: {dim}\nCAPACITY: 5\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: {format}\n\
             EDGE_WEIGHT_SECTION\n{}\nDEMAND_SECTION\n{demands}DEPOT_SECTION\n1 -1\n",
            w.join(" ")
        );
        let _ = parse(&text);
    }

    #[test]
    fn arbitrary_sol_text_never_panics(text in "(Route #[0-9]{0,2}:?( [0-9a-z-]{0,3}){0,4}|[Cc]ost:? ?[0-9.e-]{0,5}|[ -~]{0,20})(\r?\n(Route #[0-9]:( [0-9x]{1,3}){0,4}|Cost [0-9.]{0,5}|[ -~]{0,20}))*") {
        let _ = parse_sol(&text, Path::new("p.sol"));
    }
}
