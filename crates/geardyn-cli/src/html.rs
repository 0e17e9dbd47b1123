//! Self-contained HTML reports (`report.html`): no network, every figure
//! inline as a base64 PNG, tables as HTML tables.
//!
//! `geardyn reproduce` writes its report from the sections (narrative,
//! figures, the seed-vs-ours rows); every other analysis run with `-o DIR`
//! gets one generated from what it staged ([`folder_report`]: the scalars of
//! its JSON result and every figure), written through [`crate::stage`] like
//! the other outputs. A small inline script marks each image with the size
//! it decoded to (`data-decoded="W×H"`) and counts them in the page footer,
//! so a reader (and the headless-browser test) sees whether every figure
//! rendered.
use anyhow::Result;
use std::path::{Path, PathBuf};

/// `s` with `&`, `<`, `>`, `"` and `'` escaped for HTML text and attributes.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            _ => o.push(c),
        }
    }
    o
}

/// Standard base64 (RFC 4648, with padding) of `bytes`.
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut o = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        o.push(A[(n >> 18) as usize & 63] as char);
        o.push(A[(n >> 12) as usize & 63] as char);
        o.push(if c.len() > 1 {
            A[(n >> 6) as usize & 63] as char
        } else {
            '='
        });
        o.push(if c.len() > 2 {
            A[n as usize & 63] as char
        } else {
            '='
        });
    }
    o
}

/// An HTML table with `header` and `rows` (cells escaped).
pub fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = String::from("<table>\n<thead><tr>");
    for h in header {
        s.push_str(&format!("<th>{}</th>", escape(h)));
    }
    s.push_str("</tr></thead>\n<tbody>\n");
    for r in rows {
        s.push_str("<tr>");
        for c in r {
            s.push_str(&format!("<td>{}</td>", inline(c)));
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody>\n</table>\n");
    s
}

/// A figure: the PNG `png` inline (base64 data URI) with `caption`.
pub fn figure(png: &[u8], caption: &str) -> String {
    format!(
        "<figure><img alt=\"{c}\" src=\"data:image/png;base64,{}\"><figcaption>{c}</figcaption></figure>\n",
        base64(png),
        c = escape(caption)
    )
}

/// Inline Markdown of one line: `code`, **bold**, *emphasis* (escaped first).
fn inline(s: &str) -> String {
    let e = escape(s);
    let mut o = String::with_capacity(e.len());
    let (mut code, mut bold) = (false, false);
    let mut it = e.chars().peekable();
    while let Some(c) = it.next() {
        match c {
            '`' => {
                o.push_str(if code { "</code>" } else { "<code>" });
                code = !code;
            }
            '*' if !code && it.peek() == Some(&'*') => {
                it.next();
                o.push_str(if bold { "</b>" } else { "<b>" });
                bold = !bold;
            }
            _ => o.push(c),
        }
    }
    if code {
        o.push_str("</code>");
    }
    if bold {
        o.push_str("</b>");
    }
    o
}

/// The Markdown subset the reports use, as HTML: `#` headings, `|` tables
/// (the `|---|` row dropped), `*`/`-` list items, paragraphs; image lines are
/// left out (figures are inlined separately).
pub fn markdown(md: &str) -> String {
    let mut out = String::new();
    let mut para: Vec<&str> = Vec::new();
    let mut rows: Vec<Vec<String>> = Vec::new();
    let mut list: Vec<String> = Vec::new();
    fn flush(
        out: &mut String,
        para: &mut Vec<&str>,
        rows: &mut Vec<Vec<String>>,
        list: &mut Vec<String>,
    ) {
        if !para.is_empty() {
            out.push_str(&format!("<p>{}</p>\n", inline(&para.join(" "))));
            para.clear();
        }
        if !rows.is_empty() {
            let header: Vec<String> = rows.remove(0);
            let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
            out.push_str(&table(&h, rows));
            rows.clear();
        }
        if !list.is_empty() {
            out.push_str("<ul>\n");
            for l in list.iter() {
                out.push_str(&format!("<li>{}</li>\n", inline(l)));
            }
            out.push_str("</ul>\n");
            list.clear();
        }
    }
    for line in md.lines() {
        let t = line.trim();
        if t.starts_with('|') {
            if !para.is_empty() || !list.is_empty() {
                flush(&mut out, &mut para, &mut Vec::new(), &mut list);
            }
            let cells: Vec<String> = t
                .trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect();
            if cells
                .iter()
                .all(|c| c.chars().all(|ch| ch == '-' || ch == ':'))
            {
                continue;
            }
            rows.push(cells);
            continue;
        }
        if !rows.is_empty() {
            flush(&mut out, &mut Vec::new(), &mut rows, &mut Vec::new());
        }
        if t.is_empty() {
            flush(&mut out, &mut para, &mut rows, &mut list);
        } else if t.starts_with("![") {
            continue;
        } else if let Some(h) = t.strip_prefix('#') {
            flush(&mut out, &mut para, &mut rows, &mut list);
            let level = 1 + h.chars().take_while(|c| *c == '#').count();
            let level = (level + 1).min(6);
            out.push_str(&format!(
                "<h{level}>{}</h{level}>\n",
                inline(h.trim_start_matches('#').trim())
            ));
        } else if let Some(item) = t.strip_prefix("* ").or_else(|| t.strip_prefix("- ")) {
            if !para.is_empty() {
                flush(&mut out, &mut para, &mut rows, &mut Vec::new());
            }
            list.push(item.to_string());
        } else if !list.is_empty() && line.starts_with("  ") {
            // Continuation of a list item: append to it.
            if let Some(last) = list.last_mut() {
                last.push(' ');
                last.push_str(t);
            }
        } else {
            para.push(t);
        }
    }
    flush(&mut out, &mut para, &mut rows, &mut list);
    out
}

const STYLE: &str = "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}\
table{border-collapse:collapse;margin:1em 0;font-size:14px}th,td{border:1px solid #bbb;padding:3px 8px;text-align:left;vertical-align:top}\
th{background:#eee}figure{margin:1.5em 0}img{max-width:100%;border:1px solid #ddd}figcaption{font-size:13px;color:#555}\
code{background:#f4f4f4;padding:0 3px}footer{margin-top:3em;font-size:13px;color:#555}";

/// The decode check: each image gets `data-decoded="W×H"` (its natural size
/// in pixels, 0×0 when it did not decode), and the footer counts them.
const SCRIPT: &str = "window.addEventListener('load',function(){var im=document.images,n=0;\
for(var i=0;i<im.length;i++){var w=im[i].naturalWidth,h=im[i].naturalHeight;im[i].setAttribute('data-decoded',w+'x'+h);if(w>0&&h>0)n++;}\
var s=document.getElementById('figure-status');if(s)s.textContent=n+' of '+im.length+' figures rendered';});";

/// A whole page: `title` and `body` (HTML), the style, the decode script.
pub fn page(title: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{t}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{t}</h1>\n{body}\n<footer><p id=\"figure-status\">figures not checked (scripts off)</p><p>Generated by geardyn {}; self-contained: no network resources.</p></footer>\n<script>{SCRIPT}</script>\n</body>\n</html>\n",
        env!("CARGO_PKG_VERSION"),
        t = escape(title)
    )
}

/// Rows `(dotted key, value)` of the scalars of a JSON value: objects by
/// their keys, arrays of at most `MAX_ITEMS` items by index, longer arrays
/// summarised by their length; at most `MAX_ROWS` rows.
pub fn scalar_rows(v: &serde_json::Value) -> Vec<Vec<String>> {
    const MAX_ITEMS: usize = 12;
    const MAX_ROWS: usize = 400;
    fn walk(key: &str, v: &serde_json::Value, rows: &mut Vec<Vec<String>>) {
        if rows.len() >= MAX_ROWS {
            return;
        }
        use serde_json::Value as V;
        match v {
            V::Object(m) => {
                for (k, x) in m {
                    let key = if key.is_empty() {
                        k.clone()
                    } else {
                        format!("{key}.{k}")
                    };
                    walk(&key, x, rows);
                }
            }
            V::Array(a) if a.len() > MAX_ITEMS => rows.push(vec![
                key.into(),
                format!("[{} values: see the CSV files]", a.len()),
            ]),
            V::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    walk(&format!("{key}[{i}]"), x, rows);
                }
            }
            V::Null => rows.push(vec![key.into(), "—".into()]),
            V::String(s) => rows.push(vec![key.into(), s.clone()]),
            other => rows.push(vec![key.into(), other.to_string()]),
        }
    }
    let mut rows = Vec::new();
    walk("", v, &mut rows);
    rows
}

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = e.file_name().to_string_lossy().to_string();
        if name.starts_with('.') {
            continue;
        }
        if p.is_dir() {
            files_under(&p, out);
        } else {
            out.push(p);
        }
    }
}

/// The report of an analysis's output folder, from the files staged for it
/// in `staging` (`title` names the folder): the scalars of its JSON result
/// (`summary.json`, else the one top-level `*.json`), every PNG figure
/// inline, and the list of data files. `None` when the folder has neither a
/// JSON result nor a figure.
pub fn folder_report(staging: &Path, title: &str) -> Result<Option<String>> {
    let mut files = Vec::new();
    files_under(staging, &mut files);
    files.sort();
    let rel = |p: &Path| {
        p.strip_prefix(staging)
            .unwrap_or(p)
            .to_string_lossy()
            .to_string()
    };
    let top_json: Vec<&PathBuf> = files
        .iter()
        .filter(|p| p.parent() == Some(staging) && p.extension().is_some_and(|e| e == "json"))
        .collect();
    let json = top_json
        .iter()
        .find(|p| p.file_name().is_some_and(|n| n == "summary.json"))
        .or(if top_json.len() == 1 {
            top_json.first()
        } else {
            None
        });
    let pngs: Vec<&PathBuf> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    if json.is_none() && pngs.is_empty() {
        return Ok(None);
    }
    let mut body = String::new();
    if let Some(j) = json {
        let text = std::fs::read_to_string(j)?;
        let v: serde_json::Value = serde_json::from_str(&text)?;
        body.push_str(&format!(
            "<h2>Result ({})</h2>\n<p>SI units unless the key names the unit.</p>\n",
            escape(&rel(j))
        ));
        body.push_str(&table(&["quantity", "value"], &scalar_rows(&v)));
    }
    if !pngs.is_empty() {
        body.push_str("<h2>Figures</h2>\n");
        for p in &pngs {
            body.push_str(&figure(&std::fs::read(p)?, &rel(p)));
        }
    }
    let data: Vec<Vec<String>> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv" || e == "parquet"))
        .map(|p| {
            let bytes = std::fs::metadata(p).map(|m| m.len()).unwrap_or(0);
            vec![format!("`{}`", rel(p)), format!("{bytes}")]
        })
        .collect();
    if !data.is_empty() {
        body.push_str("<h2>Data files</h2>\n");
        body.push_str(&table(&["file", "bytes"], &data));
    }
    Ok(Some(page(title, &body)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_of_rfc4648_vectors() {
        // RFC 4648 §10 test vectors.
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(i.as_bytes()), o);
        }
    }

    #[test]
    fn markdown_tables_lists_and_escapes() {
        let h = markdown(
            "Intro with `code` & <x>.\n\n| a | b |\n|---|---|\n| 1 | **2** |\n\n* one\n* two\n",
        );
        assert!(
            h.contains("<p>Intro with <code>code</code> &amp; &lt;x&gt;.</p>"),
            "{h}"
        );
        assert!(h.contains("<th>a</th><th>b</th>"), "{h}");
        assert!(h.contains("<td>1</td><td><b>2</b></td>"), "{h}");
        assert!(h.contains("<li>one</li>\n<li>two</li>"), "{h}");
        assert!(!h.contains("---"), "{h}");
    }

    #[test]
    fn scalar_rows_flatten_and_summarise() {
        let v: serde_json::Value = serde_json::from_str(
            r#"{"a":1.5,"b":{"c":"x"},"d":[1,2],"e":[0,0,0,0,0,0,0,0,0,0,0,0,0]}"#,
        )
        .unwrap();
        let r = scalar_rows(&v);
        assert_eq!(r[0], vec!["a".to_string(), "1.5".into()]);
        assert_eq!(r[1], vec!["b.c".to_string(), "x".into()]);
        assert_eq!(r[2], vec!["d[0]".to_string(), "1".into()]);
        assert!(r[4][1].starts_with("[13 values"));
    }
}
