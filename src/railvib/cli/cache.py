"""``railvib cache info`` and ``railvib cache clear``: the on-disk cache of mobilities."""

from __future__ import annotations

import typer

from railvib.cli.console import handle_errors, out

cache_app = typer.Typer(help="The on-disk cache of intermediate results (transfer mobilities).",
                        no_args_is_help=True)


@cache_app.command("info")
@handle_errors
def cache_info() -> None:
    """Where the cache is, how many entries it holds and their size."""
    from railvib.cache import Cache

    info = Cache().info()
    out.print(f"cache: {info.directory}\nentries: {info.n_entries}\n"
              f"size: {info.size_bytes / 1e6:.1f} MB")


@cache_app.command("clear")
@handle_errors
def cache_clear() -> None:
    """Remove every cached entry."""
    from railvib.cache import Cache

    n = Cache().clear()
    out.print(f"removed {n} cache entries")
