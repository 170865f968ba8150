-- What is derived from a study's pieces, computed once (issue 9: reads do no simulation
-- work): the modal tables as soon as a worker compiles the study, and the result, the power
-- curve and the report page once the study is final (its pieces then never change).
CREATE TABLE derived (
    study_id UUID PRIMARY KEY REFERENCES studies (id) ON DELETE CASCADE,
    -- JSON of the modal tables per variant.
    modal    TEXT,
    -- The bodies of GET results (JSON), GET power (JSON) and GET report (HTML).
    results  TEXT,
    power    TEXT,
    report   TEXT
);
