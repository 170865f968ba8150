from enum import StrEnum


class ContactLaw(StrEnum):
    HERTZ = "hertz"
    LINEAR = "linear"

    def __str__(self) -> str:
        return str(self.value)
