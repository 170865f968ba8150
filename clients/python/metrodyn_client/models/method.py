from enum import StrEnum


class Method(StrEnum):
    SPECTRAL = "spectral"
    TIME = "time"

    def __str__(self) -> str:
        return str(self.value)
