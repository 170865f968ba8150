from enum import StrEnum


class TrackSpecType3Kind(StrEnum):
    MEASURED = "measured"

    def __str__(self) -> str:
        return str(self.value)
