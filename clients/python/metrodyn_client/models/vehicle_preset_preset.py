from enum import StrEnum


class VehiclePresetPreset(StrEnum):
    METRO_81_717 = "metro-81-717"

    def __str__(self) -> str:
        return str(self.value)
