from enum import StrEnum


class LawKind(StrEnum):
    CONSTANT = "constant"
    GROUNDHOOK = "groundhook"
    HYBRID = "hybrid"
    SKYHOOK = "skyhook"
    SKYHOOK_ON_OFF = "skyhook-on-off"

    def __str__(self) -> str:
        return str(self.value)
