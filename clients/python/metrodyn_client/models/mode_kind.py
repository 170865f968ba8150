from enum import StrEnum


class ModeKind(StrEnum):
    ABSORBER_CIRCUIT = "absorber circuit"
    BODY_BOUNCE = "body bounce"
    BODY_PITCH = "body pitch"
    BODY_ROLL = "body roll"
    BOGIE_BOUNCE = "bogie bounce"
    BOGIE_PITCH = "bogie pitch"
    BOGIE_ROLL = "bogie roll"
    WHEELSET_BOUNCE = "wheelset bounce"
    WHEELSET_ROLL = "wheelset roll"

    def __str__(self) -> str:
        return str(self.value)
