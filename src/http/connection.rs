//! The connections the service accepts, wrapped so that hyper's own error answers are
//! problem details too.
//!
//! hyper answers a request it cannot parse by itself, before any middleware runs: a request
//! target over 64 KiB gets 414, oversized headers 431, a malformed request line 400, each
//! with an empty body. The wrapper recognises exactly those answers as they are written (an
//! error status with `content-length: 0` and no content type, which no response of the
//! application has: [`crate::http::problem::finish_problems`] gives every error a body) and writes
//! a problem in their place. hyper closes the connection after them, so nothing follows.

use std::io;
use std::net::SocketAddr;
use std::pin::Pin;
use std::task::{Context, Poll, ready};

use axum::serve::Listener;
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::net::{TcpListener, TcpStream};

use crate::http::problem::{PROBLEM_JSON, Problem};

/// A TCP listener whose connections are [`ProblemIo`].
pub struct ProblemListener(pub TcpListener);

impl Listener for ProblemListener {
    type Io = ProblemIo;
    type Addr = SocketAddr;

    async fn accept(&mut self) -> (ProblemIo, SocketAddr) {
        let (stream, addr) = Listener::accept(&mut self.0).await;
        (
            ProblemIo {
                inner: stream,
                pending: Vec::new(),
            },
            addr,
        )
    }

    fn local_addr(&self) -> io::Result<SocketAddr> {
        self.0.local_addr()
    }
}

/// A connection; `pending` holds the rest of a rewritten answer not yet written.
pub struct ProblemIo {
    inner: TcpStream,
    pending: Vec<u8>,
}

impl ProblemIo {
    fn poll_pending(&mut self, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        while !self.pending.is_empty() {
            let n = ready!(Pin::new(&mut self.inner).poll_write(cx, &self.pending))?;
            if n == 0 {
                return Poll::Ready(Err(io::ErrorKind::WriteZero.into()));
            }
            self.pending.drain(..n);
        }
        Poll::Ready(Ok(()))
    }
}

impl AsyncRead for ProblemIo {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        Pin::new(&mut self.inner).poll_read(cx, buf)
    }
}

impl AsyncWrite for ProblemIo {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        ready!(self.poll_pending(cx))?;
        if let Some(answer) = rewrite(buf) {
            // Taken whole: the rest is written by the next write, flush or shutdown.
            self.pending = answer;
            let _ = self.poll_pending(cx)?;
            return Poll::Ready(Ok(buf.len()));
        }
        Pin::new(&mut self.inner).poll_write(cx, buf)
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        ready!(self.poll_pending(cx))?;
        Pin::new(&mut self.inner).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        ready!(self.poll_pending(cx))?;
        Pin::new(&mut self.inner).poll_shutdown(cx)
    }

    // Not vectored, so that hyper writes each head as one buffer that `rewrite` can read.
    fn is_write_vectored(&self) -> bool {
        false
    }
}

/// The problem answer in place of one of hyper's automatic error answers, if `head` is one.
fn rewrite(head: &[u8]) -> Option<Vec<u8>> {
    let text = std::str::from_utf8(head).ok()?;
    let status: u16 = text.strip_prefix("HTTP/1.1 ")?.get(..3)?.parse().ok()?;
    let lower = text.to_ascii_lowercase();
    let automatic = text.ends_with("\r\n\r\n")
        && lower.contains("\r\ncontent-length: 0\r\n")
        && !lower.contains("\r\ncontent-type:");
    let (title, detail, field) = match status {
        414 => (
            "URI Too Long",
            "the request target is longer than 64 KiB",
            "path",
        ),
        431 => (
            "Request Header Fields Too Large",
            "the request headers are too large",
            "headers",
        ),
        400 => ("Bad Request", "the request is not valid HTTP/1.1", ""),
        _ => return None,
    };
    if !automatic {
        return None;
    }
    let problem = Problem {
        kind: "about:blank".into(),
        title: title.into(),
        status,
        detail: detail.into(),
        instance: None,
        errors: vec![crate::http::problem::FieldError {
            field: field.into(),
            reason: detail.into(),
        }],
    };
    let body = serde_json::to_string(&problem).ok()?;
    let date = text
        .split("\r\n")
        .find(|line| line.to_ascii_lowercase().starts_with("date:"))
        .map_or(String::new(), |line| format!("{line}\r\n"));
    let answer = format!(
        "HTTP/1.1 {status} {title}\r\nconnection: close\r\ncontent-type: {PROBLEM_JSON}\r\n\
         x-content-type-options: nosniff\r\ncontent-length: {}\r\n{date}\r\n{body}",
        body.len()
    );
    Some(answer.into_bytes())
}

#[cfg(test)]
mod tests {
    use super::rewrite;

    #[test]
    fn only_hypers_empty_error_answers_are_rewritten() {
        let hyper = b"HTTP/1.1 414 URI Too Long\r\nconnection: close\r\ncontent-length: 0\r\n\
                      date: Tue, 15 Dec 2026 10:06:49 GMT\r\n\r\n";
        let answer = String::from_utf8(rewrite(hyper).unwrap()).unwrap();
        let (head, body) = answer.split_once("\r\n\r\n").unwrap();
        assert!(head.starts_with("HTTP/1.1 414 URI Too Long\r\n"), "{head}");
        assert!(head.contains("content-type: application/problem+json"));
        assert!(head.contains(&format!("content-length: {}", body.len())));
        assert!(head.contains("date: Tue, 15 Dec 2026"));
        let problem: serde_json::Value = serde_json::from_str(body).unwrap();
        assert_eq!(problem["status"], 414);
        // The application's own answers have bodies and content types: left alone.
        let app = b"HTTP/1.1 400 Bad Request\r\ncontent-type: application/problem+json\r\n\
                    content-length: 120\r\n\r\n";
        assert!(rewrite(app).is_none());
        let ok = b"HTTP/1.1 204 No Content\r\ncontent-length: 0\r\n\r\n";
        assert!(rewrite(ok).is_none());
    }
}
