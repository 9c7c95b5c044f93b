"""One sandboxed Jinja2 environment for every template (narration and spatial).

:class:`TemplateSandbox` is Jinja's immutable sandbox with ``StrictUndefined``
and these bounds on what a template (a user's own templates folder included)
may do:

- **Files**: includes, imports and the narrator's inlined includes read only
  regular UTF-8 text files inside the templates folder (no absolute paths, no
  ``..``, no symbolic link leading out, no binary file, at most
  :attr:`SandboxLimits.max_template_bytes`).
- **Size**: the rendered text, and every string or list a template makes on
  the way (``*``, ``+``, ``~``, ``%``, ``str.format``, filters, string
  methods), stays within :attr:`SandboxLimits.max_size`; the check comes
  before the allocation where the size can be told beforehand.
- **Work**: ``range`` gives at most :attr:`SandboxLimits.max_range` items,
  macros nest at most :attr:`SandboxLimits.max_macro_depth` deep, integers
  stay under :attr:`SandboxLimits.max_int_bits`, and one render stops after
  :attr:`SandboxLimits.render_time_s` (checked in loops, calls, operators and
  output).

Every error becomes a :class:`~review_app.errors.TemplateError` (limits:
:class:`~review_app.errors.TemplateSandboxError`) whose message names the
template file and line and what went wrong, for the CLI to print as it is.
"""

from __future__ import annotations

import contextvars
import functools
import re
import string
import time
import weakref
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import BuiltinFunctionType, TracebackType
from typing import Any, TypeGuard, cast

import jinja2
from jinja2 import meta, nodes
from jinja2.runtime import LoopContext, Macro, markup_join
from jinja2.sandbox import ImmutableSandboxedEnvironment
from jinja2.visitor import NodeTransformer

from review_app.errors import ReviewAppError, TemplateError, TemplateSandboxError

__all__ = ["DEFAULT_LIMITS", "Origin", "SandboxLimits", "TemplateSandbox"]

#: Maps a line of a compiled template's source to (the file shown to the user, its line there).
Origin = Callable[[int], tuple[str, int]]


@dataclass(frozen=True)
class SandboxLimits:
    """What one template render may use."""

    #: Characters of rendered text, and characters or items of any string or list made on the way.
    max_size: int = 100_000
    #: Items one ``range(...)`` may give.
    max_range: int = 10_000
    #: Macro calls nested in one another (a macro calling itself counts each time).
    max_macro_depth: int = 50
    #: Bits of an integer that ``*`` or ``**`` may make.
    max_int_bits: int = 10_000
    #: Seconds one render may take.
    render_time_s: float = 1.0
    #: Bytes of one template file.
    max_template_bytes: int = 1_000_000


DEFAULT_LIMITS = SandboxLimits()


@dataclass
class _Render:
    """The state of the render under way in this thread (or task)."""

    limits: SandboxLimits
    deadline: float
    depth: int = 0


_ACTIVE: contextvars.ContextVar[_Render | None] = contextvars.ContextVar("review_app_template", default=None)

_SIZED = (str, bytes, list, tuple)


class _Guard(NodeTransformer):
    """Routes every loop's iterable and every ``~`` through the sandbox's checks."""

    def visit_For(self, node: nodes.For) -> nodes.Node:  # jinja's visitor naming
        self.generic_visit(node)
        node.iter = _env_call("guard_iter", [cast(nodes.Expr, node.iter)], node.iter.lineno)
        return node

    def visit_Concat(self, node: nodes.Concat) -> nodes.Node:
        self.generic_visit(node)
        return _env_call("guard_concat", list(node.nodes), node.lineno)


def _env_call(name: str, args: list[nodes.Expr], lineno: int) -> nodes.Call:
    return nodes.Call(nodes.EnvironmentAttribute(name), args, [], None, None, lineno=lineno)


class _Loader(jinja2.BaseLoader):
    """Jinja's loader for ``{% include %}``, ``{% import %}`` and ``{% extends %}``: the sandbox's files only."""

    def __init__(self, sandbox: TemplateSandbox) -> None:
        self._sandbox = weakref.ref(sandbox)

    def get_source(
        self, environment: jinja2.Environment, template: str
    ) -> tuple[str, str, Callable[[], bool]]:
        sandbox = self._sandbox()
        assert sandbox is not None
        try:
            path, text = sandbox.read(template)
        except TemplateSandboxError:
            raise
        except TemplateError:
            raise jinja2.TemplateNotFound(template) from None  # so that ``ignore missing`` works
        mtime = path.stat().st_mtime
        return text, str(path), lambda: path.is_file() and path.stat().st_mtime == mtime


class TemplateSandbox(ImmutableSandboxedEnvironment):
    """The sandboxed environment, confined to ``folder`` (``None``: no includes at all).

    Args:
        folder: The only folder templates may read files from.
        limits: What one render may use.
        helpers: Functions the templates may call (globals), called without the
            sandbox's per-call checks; they must bound their own work.
        **options: Jinja ``Environment`` options (``trim_blocks``, ...).
    """

    intercepted_binops = frozenset({"*", "+", "**", "%"})

    def __init__(
        self,
        folder: Path | None,
        *,
        limits: SandboxLimits = DEFAULT_LIMITS,
        helpers: Mapping[str, Callable[..., Any]] | None = None,
        **options: Any,
    ) -> None:
        options.setdefault("autoescape", False)
        super().__init__(loader=None, undefined=jinja2.StrictUndefined, **options)
        self.folder = Path(folder) if folder is not None else None
        self._root = self.folder.resolve() if self.folder is not None else None
        self.limits = limits
        self.loader = _Loader(self) if self.folder is not None else None
        self.range = self._range
        self.globals["range"] = self.range
        self.globals.pop("lipsum", None)  # lipsum(n) makes n paragraphs; nothing here needs it
        for name, func in list(self.filters.items()):
            self.filters[name] = _guarded_filter(self, name, func)
        self.globals.update(helpers or {})
        # Bound methods stored once, so that ``environment.guard_iter`` is the same object each time.
        self.guard_iter = self._guard_iter
        self.guard_concat = self._guard_concat
        # Ids of live objects only: the helpers, and these three, stay referenced by the environment.
        self.trusted: frozenset[int] = frozenset(
            id(f) for f in (*(helpers or {}).values(), self.guard_iter, self.guard_concat, self.range)
        )
        self._origins: weakref.WeakKeyDictionary[jinja2.Template, Origin] = weakref.WeakKeyDictionary()

    # ------------------------------------------------------------------ files

    def resolve(self, name: str) -> Path:
        """The file of template ``name`` (relative to the folder); refused when it leads outside.

        Raises:
            TemplateSandboxError: ``name`` is absolute, has ``..``, or is a link leading out.
        """
        if self.folder is None or self._root is None:
            raise TemplateSandboxError(f"template {name!r} cannot be read: these templates have no folder")
        inside = f"templates may read only files inside {self.folder}"
        if "\0" in name:
            raise TemplateSandboxError(f"{name!r} is refused: a file name cannot hold a NUL character")
        posix = name.replace("\\", "/")
        if posix.startswith("/") or re.match(r"[A-Za-z]:", posix) or Path(name).is_absolute():
            raise TemplateSandboxError(f"{name!r} is refused: an absolute path; {inside}")
        if ".." in posix.split("/"):
            raise TemplateSandboxError(f"{name!r} is refused: '..' leaves the folder; {inside}")
        path = self.folder / posix
        real = path.resolve()
        if not real.is_relative_to(self._root):
            raise TemplateSandboxError(f"{name!r} is refused: it is a link to {real}, outside; {inside}")
        return path

    def is_template(self, name: str) -> bool:
        """Whether ``name`` is a regular file inside the folder (``False`` for any refused name)."""
        try:
            return self.resolve(name).is_file()
        except TemplateSandboxError:
            return False

    def read(self, name: str) -> tuple[Path, str]:
        """The path and text of template ``name``, checked as :meth:`resolve` does.

        Raises:
            TemplateSandboxError: refused path, not a regular file, too large, binary or not UTF-8.
            TemplateError: no such file.
        """
        path = self.resolve(name)
        if not path.exists():
            raise TemplateError(f"template {path} is missing")
        if not path.is_file():
            raise TemplateSandboxError(f"{path} is not a regular file")
        size = path.stat().st_size
        if size > self.limits.max_template_bytes:
            raise TemplateSandboxError(
                f"{path} has {size:,} bytes; a template may have at most {self.limits.max_template_bytes:,}"
            )
        data = path.read_bytes()
        if b"\0" in data:
            raise TemplateSandboxError(f"{path} is a binary file, not a text template")
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise TemplateSandboxError(
                f"{path} is not UTF-8 text (byte {exc.start} is {data[exc.start : exc.start + 1]!r})"
            ) from None
        return path, text

    # ------------------------------------------------------------------ compiling

    def _parse(self, source: str, name: str | None, filename: str | None) -> nodes.Template:
        tree = super()._parse(source, name, filename)
        guarded = _Guard().visit(tree)
        assert isinstance(guarded, nodes.Template)
        guarded.set_environment(self)  # the nodes the guard made
        return guarded

    def parse_source(self, source: str, *, origin: Origin) -> nodes.Template:
        """The syntax tree of ``source``; a syntax error names the file and line ``origin`` gives."""
        try:
            return self.parse(source)
        except jinja2.TemplateSyntaxError as exc:
            raise _syntax_error(exc, origin, self) from None
        except RecursionError:
            raise TemplateError(f"template {origin(1)[0]}: expressions nest too deeply") from None

    def undeclared_names(self, tree: nodes.Template, *, origin: Origin) -> set[str]:
        """The names ``tree`` uses that it does not set (its slots); an unknown filter names the line."""
        try:
            return meta.find_undeclared_variables(tree)
        except jinja2.TemplateSyntaxError as exc:
            raise _syntax_error(exc, origin, self) from None

    def compile_source(self, source: str, *, origin: Origin) -> jinja2.Template:
        """Compile ``source``; errors while compiling or rendering it name the place ``origin`` gives."""
        try:
            tpl = self.from_string(source)
        except jinja2.TemplateSyntaxError as exc:
            raise _syntax_error(exc, origin, self) from None
        except RecursionError:
            raise TemplateError(f"template {origin(1)[0]}: expressions nest too deeply") from None
        self._origins[tpl] = origin
        return tpl

    # ------------------------------------------------------------------ rendering

    def render_template(self, template: jinja2.Template, values: Mapping[str, Any]) -> str:
        """Render ``template`` with ``values`` within the limits.

        Raises:
            TemplateError: naming the template file and line and what went wrong.
        """
        limits = self.limits
        token = _ACTIVE.set(_Render(limits, time.monotonic() + limits.render_time_s))
        gen: Iterator[str] | None = None
        try:
            # (new_context copies the values into the context's own dict, with the globals)
            gen = template.root_render_func(
                template.new_context(values if type(values) is dict else dict(values))
            )
            parts: list[str] = []
            append = parts.append
            total = 0
            cap = limits.max_size
            # Time is checked in loops and calls; a template without them yields a bounded number of pieces.
            for piece in gen:
                total += len(piece)
                if total > cap:
                    raise _located(
                        TemplateSandboxError(f"the text is longer than {cap:,} characters"),
                        _suspended_location(gen),
                        self,
                    )
                append(piece)
            return "".join(parts)
        except Exception as exc:
            error = self._error(exc)
            close = getattr(gen, "close", None)
            if close is not None:
                close()
            if error is None:
                raise
            raise error from None
        finally:
            _ACTIVE.reset(token)

    def _error(self, exc: BaseException) -> ReviewAppError | None:
        """The user's error for ``exc`` raised while rendering, or ``None`` for a bug of ours."""
        where = _traceback_location(exc.__traceback__)
        if isinstance(exc, TemplateSandboxError) and not getattr(exc, "located", False):
            return _located(exc, where, self)
        if isinstance(exc, ReviewAppError):
            return exc
        if isinstance(exc, jinja2.UndefinedError):
            m = re.search(r"'([^']+)' is undefined", exc.message or "")
            what = f"slot {m.group(1)!r} is not filled" if m else str(exc.message)
        elif isinstance(exc, jinja2.TemplateNotFound):
            what = f"template {exc.name!r} is missing"
        elif isinstance(exc, jinja2.TemplateSyntaxError):
            inner = exc.filename or exc.name or "?"
            what = f"the included template {inner} has an error on line {exc.lineno}: {exc.message}"
        elif isinstance(exc, jinja2.TemplateError):
            what = str(exc.message or exc)
        elif isinstance(exc, RecursionError):
            what = "recursion too deep (a macro or recursive loop that calls itself without end?)"
        elif isinstance(exc, ZeroDivisionError):
            what = "division by zero"
        elif isinstance(exc, ArithmeticError | TypeError | ValueError | LookupError | AttributeError):
            what = f"{type(exc).__name__}: {exc}"
        else:
            return None
        return TemplateError(_place(where, self) + what + _line(where, self))

    # ------------------------------------------------------------------ sandbox hooks

    def call(__self, __context: Any, __obj: Any, *args: Any, **kwargs: Any) -> Any:
        if id(__obj) in __self.trusted:
            if kwargs:  # what the compiler adds inside loops and blocks, for context functions
                kwargs.pop("_loop_vars", None)
                kwargs.pop("_block_vars", None)
            return __obj(*args, **kwargs)
        _check_time()
        if isinstance(__obj, Macro):
            state = _ACTIVE.get()
            if state is not None:
                state.depth += 1
                try:
                    if state.depth > state.limits.max_macro_depth:
                        raise TemplateSandboxError(
                            f"macros nest deeper than {state.limits.max_macro_depth} "
                            f"(macro {__obj.name!r} calls itself without end?)"
                        )
                    return __self._checked(super().call(__context, __obj, *args, **kwargs), "a macro")
                finally:
                    state.depth -= 1
        elif isinstance(__obj, LoopContext) and args:
            args = (__self.guard_iter(args[0]), *args[1:])
        elif isinstance(__obj, BuiltinFunctionType) and isinstance(
            owner := getattr(__obj, "__self__", None), str
        ):
            __self._check_str_method(owner, __obj.__name__, args, kwargs)
        return __self._checked(super().call(__context, __obj, *args, **kwargs), "a call")

    def call_binop(self, context: Any, operator: str, left: Any, right: Any) -> Any:
        _check_time()
        limit = self.limits
        if operator == "*":
            for seq, n in ((left, right), (right, left)):
                if isinstance(seq, _SIZED) and isinstance(n, int) and len(seq) * n > limit.max_size:
                    raise TemplateSandboxError(
                        f"repeating a {type(seq).__name__} of length {len(seq):,} {n:,} times would make "
                        f"{len(seq) * n:,} {'characters' if isinstance(seq, str) else 'items'}; "
                        f"the limit is {limit.max_size:,}"
                    )
            if (
                _is_int(left)
                and _is_int(right)
                and left.bit_length() + right.bit_length() > limit.max_int_bits
            ):
                raise TemplateSandboxError(f"a product of more than {limit.max_int_bits:,} bits")
        elif operator == "+":
            if isinstance(left, _SIZED) and isinstance(right, _SIZED):
                self._check_size(len(left) + len(right), "'+'")
        elif operator == "**":
            if (
                _is_int(left)
                and _is_int(right)
                and right > 0
                and abs(left) > 1
                and (left.bit_length() - 1) * right > limit.max_int_bits
            ):
                raise TemplateSandboxError(
                    f"{left} ** {right} has more than {limit.max_int_bits:,} bits; the limit is {limit.max_int_bits:,}"
                )
        elif operator == "%" and isinstance(left, str):
            self._check_format(left, printf=True)
        return self._checked(self.binop_table[operator](left, right), repr(operator))

    def wrap_str_format(self, value: Any) -> Callable[..., str] | None:
        wrapped = super().wrap_str_format(value)
        if wrapped is not None:
            self._check_format(value.__self__, printf=False)
        return wrapped

    # ------------------------------------------------------------------ helpers of the hooks

    def _range(self, *args: int) -> range:
        rng = range(*args)
        if len(rng) > self.limits.max_range:
            raise TemplateSandboxError(
                f"range({', '.join(map(str, args))}) has {len(rng):,} items; "
                f"a template may make at most {self.limits.max_range:,}"
            )
        return rng

    def _guard_iter(self, iterable: Any) -> Any:
        if isinstance(iterable, jinja2.Undefined) or _ACTIVE.get() is None:
            return iterable
        return _ticking(iterable)

    def _guard_concat(self, *parts: Any) -> str:
        texts = [p if isinstance(p, str) else str(p) for p in parts]
        self._check_size(sum(map(len, texts)), "'~'")
        if self.autoescape:
            return markup_join(parts)
        return "".join(texts)

    def _check_size(self, n: int, what: str) -> None:
        if n > self.limits.max_size:
            raise TemplateSandboxError(
                f"{what} would make {n:,} characters or items; the limit is {self.limits.max_size:,}"
            )

    def _checked(self, result: Any, what: str) -> Any:
        if isinstance(result, (*_SIZED, dict, set)) and len(result) > self.limits.max_size:
            raise TemplateSandboxError(
                f"{what} made {len(result):,} characters or items; the limit is {self.limits.max_size:,}"
            )
        if _is_int(result) and result.bit_length() > self.limits.max_int_bits:
            raise TemplateSandboxError(
                f"{what} made an integer of more than {self.limits.max_int_bits:,} bits"
            )
        return result

    def _check_format(self, fmt: str, *, printf: bool) -> None:
        """Refuse a format string whose widths or precisions exceed the size limit."""
        cap = self.limits.max_size
        if printf:
            for m in re.finditer(r"%(?:\([^)]*\))?[#0 +-]*(\*|\d+)?(?:\.(\*|\d+))?", fmt):
                for n in m.groups():
                    if n == "*" or (n is not None and int(n) > cap):
                        raise TemplateSandboxError(
                            f"the format {m.group(0)!r} asks for a width over the limit of {cap:,} characters"
                        )
            return
        try:
            fields = list(string.Formatter().parse(fmt))
        except ValueError:
            return  # str.format reports it
        for _, _, spec, _ in fields:
            if spec and ("{" in spec or any(int(n) > cap for n in re.findall(r"\d+", spec))):
                raise TemplateSandboxError(
                    f"the format spec {spec!r} asks for a width over the limit of {cap:,} characters "
                    "(or takes it from an argument)"
                )

    def _check_str_method(self, s: str, name: str, args: tuple[Any, ...], kwargs: Mapping[str, Any]) -> None:
        """Refuse, before it runs, a string method whose result would be over the size limit."""
        arg = args[0] if args else next(iter(kwargs.values()), None)
        est = 0
        if name in ("center", "ljust", "rjust", "zfill") and _is_int(arg):
            est = arg
        elif name == "expandtabs":
            tabsize = arg if _is_int(arg) else 8
            est = len(s) + s.count("\t") * tabsize
        elif name == "replace" and len(args) >= 2 and isinstance(args[0], str) and isinstance(args[1], str):
            est = _replaced_size(s, args[0], args[1], args[2] if len(args) > 2 else -1)
        elif name == "join" and isinstance(arg, list | tuple):
            est = len(s) * max(len(arg) - 1, 0) + sum(len(x) for x in arg if isinstance(x, str))
        elif name == "translate" and isinstance(arg, dict):
            longest = max((len(v) for v in arg.values() if isinstance(v, str)), default=1)
            est = len(s) * longest
        self._check_size(est, f"str.{name}")


def _is_int(x: Any) -> TypeGuard[int]:
    return isinstance(x, int) and not isinstance(x, bool)


def _replaced_size(s: str, old: str, new: str, count: Any) -> int:
    hits = s.count(old) if old else len(s) + 1
    if _is_int(count) and count >= 0:
        hits = min(hits, count)
    return len(s) + hits * max(len(new) - len(old), 0)


def _check_time() -> None:
    state = _ACTIVE.get()
    if state is not None and time.monotonic() > state.deadline:
        raise TemplateSandboxError(
            f"rendering took longer than {state.limits.render_time_s:g} s (a loop too long or without end?)"
        )


def _ticking(iterable: Iterable[Any]) -> Iterator[Any]:
    for i, item in enumerate(iterable):
        if not i & 63:
            _check_time()
        yield item


# ---------------------------------------------------------------------- filters


def _filter_precheck(
    env: TemplateSandbox, name: str, value: Any, args: tuple[Any, ...], kwargs: Mapping[str, Any]
) -> None:
    """Refuse, before it runs, a filter call whose result would be over the size limit."""

    def arg(i: int, key: str, default: Any) -> Any:
        return args[i] if len(args) > i else kwargs.get(key, default)

    cap = env.limits.max_size
    est = 0
    if name == "center":
        est = arg(0, "width", 80)
    elif name == "indent" and isinstance(value, str):
        width = arg(0, "width", 4)
        per_line = len(width) if isinstance(width, str) else width if _is_int(width) else 0
        est = len(value) + (value.count("\n") + 1) * per_line
    elif name == "replace" and isinstance(value, str):
        old, new = str(arg(0, "old", "")), str(arg(1, "new", ""))
        est = _replaced_size(value, old, new, arg(2, "count", None))
    elif name == "join" and isinstance(value, list | tuple):
        sep = str(arg(0, "d", ""))
        est = len(sep) * max(len(value) - 1, 0) + sum(len(x) for x in value if isinstance(x, str))
    elif name == "format" and isinstance(value, str):
        env._check_format(value, printf=True)
    elif name == "wordwrap" and isinstance(value, str):
        width = arg(0, "width", 79)
        wrap = arg(2, "wrapstring", None)
        if _is_int(width) and isinstance(wrap, str):
            est = len(value) + (len(value) // max(width, 1) + 1) * len(wrap)
    elif name in ("batch", "slice"):
        est = arg(0, "linecount" if name == "batch" else "slices", 0)
    elif name == "sum" and isinstance(arg(1, "start", 0), _SIZED) and isinstance(value, list | tuple):
        est = len(arg(1, "start", 0)) + sum(len(x) for x in value if isinstance(x, _SIZED))
    elif name == "tojson":
        indent = arg(0, "indent", None)
        if _is_int(indent) and indent > 100:
            raise TemplateSandboxError(f"tojson(indent={indent}): the indent may be at most 100")
    if _is_int(est) and est > cap:
        raise TemplateSandboxError(
            f"filter {name!r} would make {est:,} characters or items; the limit is {cap:,}"
        )


def _guarded_filter(env: TemplateSandbox, name: str, func: Callable[..., Any]) -> Callable[..., Any]:
    """``func`` with its size checked before (where it can be told) and after each call."""
    skip = 1 if getattr(func, "jinja_pass_arg", None) is not None else 0

    @functools.wraps(func)
    def guarded(*args: Any, **kwargs: Any) -> Any:
        if len(args) > skip:
            _filter_precheck(env, name, args[skip], args[skip + 1 :], kwargs)
        return env._checked(func(*args, **kwargs), f"filter {name!r}")

    return guarded


# ---------------------------------------------------------------------- locating errors

#: (template, its source line) of an error, innermost; ``None`` when no template frame is known.
_Where = tuple[jinja2.Template, int] | None


def _traceback_location(tb: TracebackType | None) -> _Where:
    where: _Where = None
    while tb is not None:
        template = tb.tb_frame.f_globals.get("__jinja_template__")
        if template is not None:
            where = (template, template.get_corresponding_lineno(tb.tb_lineno))
        tb = tb.tb_next
    return where


def _suspended_location(gen: Any) -> _Where:
    where: _Where = None
    while gen is not None and getattr(gen, "gi_frame", None) is not None:
        frame = gen.gi_frame
        template = frame.f_globals.get("__jinja_template__")
        if template is not None:
            where = (template, template.get_corresponding_lineno(frame.f_lineno))
        gen = getattr(gen, "gi_yieldfrom", None)
    return where


def _origin_of(where: _Where, env: TemplateSandbox) -> tuple[str, int] | None:
    if where is None:
        return None
    template, line = where
    origin = env._origins.get(template)
    if origin is not None:
        return origin(line)
    return (template.filename or template.name or "<template>", line)


def _place(where: _Where, env: TemplateSandbox) -> str:
    hit = _origin_of(where, env)
    return f"template {hit[0]}: " if hit else "template: "


def _line(where: _Where, env: TemplateSandbox) -> str:
    hit = _origin_of(where, env)
    return f" (line {hit[1]})" if hit else ""


def _located(exc: TemplateSandboxError, where: _Where, env: TemplateSandbox) -> TemplateSandboxError:
    located = TemplateSandboxError(_place(where, env) + str(exc) + _line(where, env))
    located.located = True  # type: ignore[attr-defined]
    return located


def _syntax_error(exc: jinja2.TemplateSyntaxError, origin: Origin, env: TemplateSandbox) -> TemplateError:
    """A compile error of a template, naming the file and line and, for an unknown name, the known ones."""
    file, line = origin(exc.lineno or 1)
    message = exc.message or "syntax error"
    m = re.match(r"No (filter|test) named '([^']+)'", message)
    if m:
        known = env.filters if m.group(1) == "filter" else env.tests
        message = f"no {m.group(1)} named {m.group(2)!r}; known {m.group(1)}s: {', '.join(sorted(known))}"
    else:
        message = f"syntax error: {message}"
    return TemplateError(f"template {file}: {message} (line {line})")
