//! The TCP connection to rcssserver3d: every message in both directions is a
//! 4-byte big-endian length, then ASCII S-expressions (protocol.md §2).
//!
//! Frames are capped at [`MAX_FRAME`]: a length prefix beyond it (a broken
//! or hostile peer) is never allocated, and ends the connection with a clear
//! error.

use bytes::{Bytes, BytesMut};
use futures_util::{SinkExt, StreamExt};
use tokio::net::TcpStream;
use tokio_util::codec::{Framed, LengthDelimitedCodec};

/// Largest server message accepted. Real NAO messages are 0.6-3 KB.
pub const MAX_FRAME: usize = 1 << 20;

/// Why the connection ended or failed.
#[derive(Debug, thiserror::Error)]
pub enum ConnectionError {
    #[error("cannot connect to {addr}: {source}")]
    Connect {
        addr: String,
        source: std::io::Error,
    },
    #[error("the server closed the connection")]
    Closed,
    #[error("connection failed: {0}")]
    Io(std::io::Error),
}

/// The length-prefix codec with the frame cap.
pub fn codec() -> LengthDelimitedCodec {
    LengthDelimitedCodec::builder()
        .big_endian()
        .length_field_length(4)
        .max_frame_length(MAX_FRAME)
        .new_codec()
}

/// A framed server connection.
pub struct Connection {
    framed: Framed<TcpStream, LengthDelimitedCodec>,
}

impl Connection {
    pub async fn connect(host: &str, port: u16) -> Result<Connection, ConnectionError> {
        let addr = format!("{host}:{port}");
        let stream = TcpStream::connect(&addr)
            .await
            .map_err(|source| ConnectionError::Connect { addr, source })?;
        stream.set_nodelay(true).map_err(ConnectionError::Io)?;
        Ok(Connection {
            framed: Framed::new(stream, codec()),
        })
    }

    /// The next whole message. A frame over [`MAX_FRAME`] is an error
    /// (`InvalidData`, "frame size too big").
    pub async fn receive(&mut self) -> Result<BytesMut, ConnectionError> {
        match self.framed.next().await {
            Some(Ok(frame)) => Ok(frame),
            Some(Err(e)) => Err(ConnectionError::Io(e)),
            None => Err(ConnectionError::Closed),
        }
    }

    /// Whether another whole message is already buffered, so a late agent
    /// can drain the queue and answer only the newest one.
    pub fn has_buffered_frame(&self) -> bool {
        let buf = self.framed.read_buffer();
        buf.len() >= 4 && {
            let n = u32::from_be_bytes([buf[0], buf[1], buf[2], buf[3]]) as usize;
            buf.len() >= 4 + n
        }
    }

    pub async fn send(&mut self, text: &str) -> Result<(), ConnectionError> {
        self.framed
            .send(Bytes::copy_from_slice(text.as_bytes()))
            .await
            .map_err(ConnectionError::Io)
    }
}
