//! The page, embedded in the binary (no build step): one HTML file, one script, one style
//! sheet, plain browser APIs only (canvas, WebSocket, Pointer Events, fetch).

/// `/`.
pub const INDEX: &str = include_str!("page/index.html");
/// `/app.js`.
pub const APP_JS: &str = include_str!("page/app.js");
/// `/app.css`.
pub const APP_CSS: &str = include_str!("page/app.css");
