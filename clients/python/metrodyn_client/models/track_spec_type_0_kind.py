from enum import StrEnum


class TrackSpecType0Kind(StrEnum):
    RANDOM = "random"

    def __str__(self) -> str:
        return str(self.value)
