from enum import StrEnum


class BuiltInVariant(StrEnum):
    ELECTROMECHANICAL = "electromechanical"
    SPRING = "spring"

    def __str__(self) -> str:
        return str(self.value)
