from enum import StrEnum


class RnBound(StrEnum):
    R_MAX = "r_max"
    R_MIN = "r_min"

    def __str__(self) -> str:
        return str(self.value)
