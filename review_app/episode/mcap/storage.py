"""Episode files in a folder or in object storage: a path, or a URL opened through fsspec.

Anything with ``://`` (``s3://bucket/x.mcap``, ``memory://eps/x.mcap``,
``file:///data/x.mcap``) is a URL: :func:`open_binary` opens it with
``fsspec.open(url, "rb")``, a seekable file object that reads by range
requests, so the stream reader fetches only the summary and the chunks it needs.
"""

from __future__ import annotations

from pathlib import Path
from typing import IO, Any

from review_app.errors import EpisodeFileError

__all__ = ["EpisodeURL", "episode_location", "is_url", "open_binary"]


def is_url(location: object) -> bool:
    """Whether ``location`` names a file by URL (it holds ``://``)."""
    return isinstance(location, (str, EpisodeURL)) and "://" in str(location)


class EpisodeURL:
    """An episode file named by URL, with the parts of a :class:`Path` the CLI uses."""

    def __init__(self, url: str) -> None:
        self.url = url
        tail = url.split("://", 1)[1].split("?", 1)[0].rstrip("/")
        self.name = tail.rsplit("/", 1)[-1]
        self.suffix = Path(self.name).suffix
        self.stem = Path(self.name).stem

    def __str__(self) -> str:
        return self.url

    def __repr__(self) -> str:
        return f"EpisodeURL({self.url!r})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, EpisodeURL) and other.url == self.url

    def __hash__(self) -> int:
        return hash(self.url)

    def resolve(self) -> str:
        """The URL itself (what a memory stores as the episode's source path)."""
        return self.url

    def is_file(self) -> bool:
        fs, path = _fs(self.url)
        try:
            return bool(fs.isfile(path))
        except Exception:  # an unreachable store: reported when it is opened
            return False

    def with_suffix(self, suffix: str) -> Path:
        return Path(self.name).with_suffix(suffix)


def episode_location(value: str) -> Path | EpisodeURL:
    """An argument naming an episode file: a URL stays a URL, anything else is a path."""
    return EpisodeURL(value) if "://" in value else Path(value)


def _fs(url: str) -> tuple[Any, str]:
    try:
        import fsspec
    except ImportError:  # pragma: no cover - a dependency
        raise EpisodeFileError(
            f"cannot open {url}: reading episode URLs needs fsspec (pip install fsspec)"
        ) from None
    try:
        fs, path = fsspec.core.url_to_fs(url)
    except (ImportError, ValueError) as exc:
        raise EpisodeFileError(f"cannot open episode file {url}: {exc}") from None
    return fs, path


def open_binary(location: str | Path | EpisodeURL) -> tuple[IO[bytes], str, int]:
    """Open an episode file for reading: (binary file object, display name, size in bytes).

    Raises:
        EpisodeFileError: the file cannot be opened (naming it and why).
    """
    if not is_url(location):
        path = Path(location)  # type: ignore[arg-type]
        try:
            f: IO[bytes] = path.open("rb")
        except OSError as exc:
            raise EpisodeFileError(f"cannot open episode file {path}: {exc.strerror or exc}") from None
        f.seek(0, 2)
        size = f.tell()
        f.seek(0)
        return f, path.name, size
    url = str(location)
    fs, key = _fs(url)
    try:
        size = int(fs.size(key))
        f = fs.open(key, "rb")
    except FileNotFoundError:
        raise EpisodeFileError(f"cannot open episode file {url}: no such file") from None
    except Exception as exc:  # the store's own errors (permissions, network)
        raise EpisodeFileError(f"cannot open episode file {url}: {exc}") from None
    return f, EpisodeURL(url).name, size
