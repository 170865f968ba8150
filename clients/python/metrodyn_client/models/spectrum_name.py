from enum import StrEnum


class SpectrumName(StrEnum):
    FRA_1 = "fra-1"
    FRA_2 = "fra-2"
    FRA_3 = "fra-3"
    FRA_4 = "fra-4"
    FRA_5 = "fra-5"
    FRA_6 = "fra-6"
    ORE_B176_HIGH = "ore-b176-high"
    ORE_B176_LOW = "ore-b176-low"
    PAPER_TABLE_2 = "paper-table-2"

    def __str__(self) -> str:
        return str(self.value)
