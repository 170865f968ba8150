from enum import StrEnum


class TrackSpecType1Kind(StrEnum):
    HARMONIC = "harmonic"

    def __str__(self) -> str:
        return str(self.value)
