//! Semihosting stdout, line-buffered.

use core::fmt::{self, Write};

use cortex_m_semihosting::hio;

/// Semihosting stdout with a line buffer: one host call per line instead
/// of one per formatted fragment. Output is lost, not an error, when the
/// host offers no stdout.
pub struct Out {
    host: Option<hio::HostStream>,
    buf: [u8; 512],
    len: usize,
}

impl Out {
    pub fn new() -> Self {
        Out {
            host: hio::hstdout().ok(),
            buf: [0; 512],
            len: 0,
        }
    }

    fn flush(&mut self) {
        if let Some(h) = self.host.as_mut() {
            let _ = h.write_all(&self.buf[..self.len]);
        }
        self.len = 0;
    }
}

impl Write for Out {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for &b in s.as_bytes() {
            if self.len == self.buf.len() {
                self.flush();
            }
            self.buf[self.len] = b;
            self.len += 1;
            if b == b'\n' {
                self.flush();
            }
        }
        Ok(())
    }
}
