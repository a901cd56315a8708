//! How an error and its causes read as one line, the same in the `nrr` binary and in the
//! Python package.

/// The messages of `err` and its causes joined by `: `, leaving out a cause that the message
/// before it already ends with (library errors that print their source themselves).
///
/// ```
/// #[derive(Debug, thiserror::Error)]
/// #[error("reading best.sol: {0}")]
/// struct Outer(#[source] std::io::Error);
///
/// let err = Outer(std::io::Error::other("disk full"));
/// assert_eq!(nrr_core::error_chain(&err), "reading best.sol: disk full");
/// ```
pub fn error_chain(err: &(dyn std::error::Error + 'static)) -> String {
    let mut text = err.to_string();
    let mut cause = err.source();
    while let Some(c) = cause {
        let message = c.to_string();
        if !text.ends_with(&message) {
            text.push_str(": ");
            text.push_str(&message);
        }
        cause = c.source();
    }
    text
}
