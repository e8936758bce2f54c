"""Name -> object registries, so schemes and integrators are selectable by name
and testable in a loop."""

from __future__ import annotations


class Registry(dict):
    """A dict with a decorator that adds entries and a lookup that names the choices."""

    def __init__(self, what: str):
        super().__init__()
        self.what = what

    def register(self, name: str):
        def add(obj):
            if name in self:
                raise ValueError(f"{self.what} {name!r} is registered twice")
            self[name] = obj
            return obj

        return add

    def typed(self, name: str):
        """A class decorator: register the class under `name` and set its `type` to it."""
        def add(cls):
            cls.type = name
            return self.register(name)(cls)

        return add

    def get(self, name: str):  # type: ignore[override]
        try:
            return self[name]
        except KeyError:
            choices = ", ".join(sorted(self))
            raise KeyError(f"unknown {self.what} {name!r}; choose one of: {choices}") from None
