from enum import StrEnum


class EventType(StrEnum):
    STUDY_CANCELLED = "study.cancelled"
    STUDY_FAILED = "study.failed"
    STUDY_PROGRESS = "study.progress"
    STUDY_SUCCEEDED = "study.succeeded"

    def __str__(self) -> str:
        return str(self.value)
