from enum import StrEnum


class LimitsKeyword(StrEnum):
    LIMITS = "limits"
    NONE = "none"

    def __str__(self) -> str:
        return str(self.value)
