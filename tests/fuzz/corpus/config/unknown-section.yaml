pipe: {}
detector: {}
alarms: {}
