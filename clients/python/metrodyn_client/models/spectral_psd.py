from enum import StrEnum


class SpectralPsd(StrEnum):
    IDEAL = "ideal"
    TRUNCATED = "truncated"

    def __str__(self) -> str:
        return str(self.value)
