"""Building a plug-in from its config node (``hydra.utils.instantiate``) with one-line errors."""

from __future__ import annotations

import inspect
from typing import Any

from hydra.errors import InstantiationException
from hydra.utils import get_object, instantiate
from omegaconf import OmegaConf

from orbcatch.errors import OrbCatchError


class PluginError(OrbCatchError, ValueError):
    """A student's plug-in broke its interface; the message names it and what is allowed."""


def target_of(node: Any) -> str | None:
    """The ``_target_`` of a config node, or None when the slot is empty (``_target_: null``)."""
    if node is None or not OmegaConf.is_dict(node) and not isinstance(node, dict):
        return None
    return node.get("_target_")


def build(node: Any, key: str, partial_functions: bool = True, partial_classes: bool = False) -> Any:
    """Instantiate ``node``; a function target becomes ``functools.partial`` (its other keys are
    keyword arguments), a class is called with them -- or partial too, for wrappers (the env
    comes later).  An explicit ``_partial_`` key wins.  Import errors become one line."""
    target = target_of(node)
    try:
        obj = get_object(target)
    except Exception as err:  # hydra raises ImportError or its own; one line either way
        raise PluginError(f"{key}._target_ = {target!r} cannot be imported ({str(err).splitlines()[0]}); "
                          "allowed: a dotted path importable from the current directory, "
                          "e.g. examples.student.reward.closer_to_the_orb") from err
    partial = partial_classes if inspect.isclass(obj) else partial_functions
    if "_partial_" in node:
        partial = bool(node["_partial_"])
    try:
        return instantiate(node, _partial_=partial)
    except InstantiationException as err:
        raise PluginError(f"{key}: building {target} failed ({str(err).splitlines()[-1].strip()}); "
                          f"allowed: the keyword arguments its signature takes") from err


def _name(obj: Any) -> str:
    target = getattr(obj, "func", obj)  # a functools.partial names its function
    if not (inspect.isfunction(target) or inspect.isclass(target)):
        target = type(target)
    return f"{target.__module__}.{target.__qualname__}"


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
