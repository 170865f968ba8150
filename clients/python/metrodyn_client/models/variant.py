from enum import StrEnum


class Variant(StrEnum):
    ELECTROMECHANICAL = "electromechanical"
    SPRING = "spring"

    def __str__(self) -> str:
        return str(self.value)
