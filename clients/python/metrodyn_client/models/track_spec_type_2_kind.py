from enum import StrEnum


class TrackSpecType2Kind(StrEnum):
    BUMP = "bump"

    def __str__(self) -> str:
        return str(self.value)
